# Human-only demonstrations: glove (+ cameras) recorded, actions retargeted into realman_inspire's action space.
#   lerobot-record --config_path=robots/configs/record_human.yaml \
#     --dataset.repo_id=local/human_cup --dataset.root=data/human_cup --dataset.single_task="grasp the cup"
# Use the same teleop id (calibration) and action_space as for the robot episodes.
robot:
  type: unitachand_human
  id: human
  action_space: eef
  glove: {host: 0.0.0.0, port: 9870}
teleop:
  type: unitachand_glove
  id: glove
  action_space: eef
  glove: {host: 0.0.0.0, port: 9870}
dataset:
  repo_id: local/unitachand_human
  root: data/unitachand_human
  single_task: grasp the object
  fps: 40
  episode_time_s: 30
  reset_time_s: 10
  num_episodes: 20
  video: true
  streaming_encoding: true
  encoder_threads: 2
  push_to_hub: false
play_sounds: false
