# UniTacHand "mixed" dataset: human (glove) and robot (Inspire) demonstrations in one common schema, for
# co-training with stock lerobot-train (which trains on one dataset). Written by `unitachand dataset mix`.
# Every frame has both domains' tactile and pose keys; the absent domain's are zeros and its validity mask
# is 0. observation.state and action are in the robot's spaces (human demonstrations are retargeted).
# See paired.yaml for the symbols and names sources.
kind: mixed
description: Human and robot demonstrations in one schema for co-training; per-frame domain, zeros where a domain is absent.
robot_type: unitachand_mixed
domain: null  # varies per frame
cameras:  # observation.images.<name>, declared at write time as {name: {shape: [H, W, 3], dtype: video|image}}
  dtypes: [video, image]
  description: "RGB camera frames, uint8 (H, W, 3)."
features:
  observation.domain: {dtype: int64, shape: [1], names: null,
    description: "Tactile domain of the frame: 0 human (glove), 1 robot (Inspire)."}
  observation.object_id: {dtype: int64, shape: [1], names: null,
    description: "Index of the touched object in the source dataset's objects table (-1 = unknown)."}
  observation.category_id: {dtype: int64, shape: [1], names: null,
    description: "Index of the object's category (-1 = unknown)."}
  observation.glove.raw: {dtype: float32, shape: [GLOVE], names: glove_layout,
    description: "Raw glove pressures in device units (zeros in robot frames)."}
  observation.glove.pose: {dtype: float32, shape: [60], names: hand_pose,
    description: "Human pose feature: keypoints 1..20 minus the wrist, metres (zeros in robot frames)."}
  observation.glove.valid: {dtype: float32, shape: [1], names: null,
    description: "1 where the glove keys hold data (human frames), 0 where they are zero padding."}
  observation.inspire.raw: {dtype: float32, shape: [1062], names: inspire_layout,
    description: "Raw Inspire taxel readings 0..4095 (zeros in human frames)."}
  observation.inspire.joints: {dtype: float32, shape: [6], names: inspire_dofs,
    description: "Inspire joint positions in radians (zeros in human frames)."}
  observation.inspire.valid: {dtype: float32, shape: [1], names: null,
    description: "1 where the Inspire keys hold data (robot frames), 0 where they are zero padding."}
  observation.uv.human: {dtype: float32, shape: [D], names: null,
    description: "Compact UV vector of the glove frame (zeros in robot frames)."}
  observation.uv.robot: {dtype: float32, shape: [D], names: null,
    description: "Compact UV vector of the Inspire frame (zeros in human frames)."}
  observation.state: {dtype: float32, shape: [STATE], names: state_names,
    description: "Task-defined proprioception in the robot's space, same names in both domains."}
  action: {dtype: float32, shape: [ACTION], names: action_names,
    description: "Task-defined action in the robot's action space, same names in both domains."}
