# UniTacHand "paired" dataset: each frame has the glove and the Inspire hand touching the same object in
# corresponding poses (the simulator's output); it trains the tactile alignment (paper §3.2).
# Shapes may use symbols resolved at write time: GLOVE = the glove layout's sensor count,
# D = the projector's compact UV dimension. Names sources: glove_layout, inspire_layout, inspire_dofs,
# hand_keypoints (kp00_x .. kp20_z), hand_pose (kp01_x .. kp20_z), state_names, action_names, a list, null.
kind: paired
description: Paired human-glove / Inspire-hand tactile frames for training the UniTacHand alignment.
robot_type: unitachand_paired
domain: null  # observation.domain value (0 human, 1 robot); null = the key is absent
cameras: false
features:
  observation.trajectory: {dtype: int64, shape: [1], names: null,
    description: "Index of the demonstration this frame belongs to (an episode is one recording session of one object)."}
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
  observation.inspire.raw: {dtype: float32, shape: [1062], names: inspire_layout,
    description: "Raw Inspire taxel readings (0..4095) in tactile-vector (Modbus address) order."}
  observation.inspire.joints: {dtype: float32, shape: [6], names: inspire_dofs,
    description: "Inspire joint positions in radians, DoF order pinky, ring, middle, index, thumb_bend, thumb_rotation."}
  observation.uv.human: {dtype: float32, shape: [D], names: null,
    description: "Compact UV vector of the glove frame (projector.compact('glove', raw))."}
  observation.uv.robot: {dtype: float32, shape: [D], names: null,
    description: "Compact UV vector of the Inspire frame (projector.compact('inspire', raw))."}
  action: {dtype: float32, shape: [6], names: inspire_dofs,
    description: "Inspire joint targets in radians (the retargeted human pose)."}
