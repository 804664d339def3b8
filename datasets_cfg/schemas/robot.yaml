# UniTacHand "robot" dataset: teleoperated or autonomous episodes of the RealMan arm + Inspire hand.
# See paired.yaml for the symbols and names sources; STATE and ACTION are the lengths of the
# state_names / action_names given at write time.
kind: robot
description: Robot episodes of the Inspire hand (1062 taxels) on the RealMan arm.
robot_type: realman_inspire
domain: 1
cameras:  # observation.images.<name>, declared at write time as {name: {shape: [H, W, 3], dtype: video|image}}
  dtypes: [video, image]
  description: "RGB camera frames, uint8 (H, W, 3)."
features:
  observation.domain: {dtype: int64, shape: [1], names: null,
    description: "Tactile domain of the frame: 0 human (glove), 1 robot (Inspire)."}
  observation.object_id: {dtype: int64, shape: [1], names: null,
    description: "Index of the touched object in the dataset's objects table (-1 = unknown)."}
  observation.category_id: {dtype: int64, shape: [1], names: null,
    description: "Index of the object's category (-1 = unknown)."}
  observation.inspire.raw: {dtype: float32, shape: [1062], names: inspire_layout,
    description: "Raw Inspire taxel readings (0..4095) in tactile-vector (Modbus address) order."}
  observation.inspire.joints: {dtype: float32, shape: [6], names: inspire_dofs,
    description: "Inspire joint positions in radians, DoF order pinky, ring, middle, index, thumb_bend, thumb_rotation."}
  observation.uv.robot: {dtype: float32, shape: [D], names: null,
    description: "Compact UV vector of the Inspire frame (projector.compact('inspire', raw))."}
  observation.state: {dtype: float32, shape: [STATE], names: state_names,
    description: "Task-defined proprioception (e.g. arm joints, end-effector pose)."}
  action: {dtype: float32, shape: [ACTION], names: action_names,
    description: "Task-defined action (e.g. arm targets + Inspire joint targets in radians)."}
