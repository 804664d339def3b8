# UniTacHand "human" dataset: demonstrations recorded with the tactile glove (no robot), whose actions are
# already expressed in the robot's action space (retargeted). See paired.yaml for the symbols and names sources;
# STATE and ACTION are the lengths of the state_names / action_names given at write time.
kind: human
description: Human demonstrations with the 137-sensor tactile glove, actions in the robot's action space.
robot_type: unitachand_glove
domain: 0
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
  observation.glove.raw: {dtype: float32, shape: [GLOVE], names: glove_layout,
    description: "Raw glove pressures in device units, in the glove layout's sensor order."}
  observation.glove.keypoints: {dtype: float32, shape: [63], names: hand_keypoints,
    description: "21 hand keypoints (OpenPose order) in the hand frame, metres, flattened row-major."}
  observation.glove.pose: {dtype: float32, shape: [60], names: hand_pose,
    description: "Human pose feature: keypoints 1..20 minus keypoint 0 (wrist), flattened, metres."}
  observation.glove.wrist_pose: {dtype: float32, shape: [7], names: [x, y, z, qx, qy, qz, qw],
    description: "Wrist pose in the world frame: position (m) and unit quaternion (x, y, z, w)."}
  observation.uv.human: {dtype: float32, shape: [D], names: null,
    description: "Compact UV vector of the glove frame (projector.compact('glove', raw))."}
  observation.state: {dtype: float32, shape: [STATE], names: state_names,
    description: "Task-defined proprioception (e.g. arm joints or end-effector pose)."}
  action: {dtype: float32, shape: [ACTION], names: action_names,
    description: "Task-defined action in the robot's action space (e.g. arm targets + Inspire joint targets)."}
