# Paired human-robot touch: the glove drives the Inspire hand (no arm), glove and hand recorded frame by frame.
#   lerobot-record --config_path=robots/configs/record_paired.yaml \
#     --dataset.repo_id=local/paired_ball --dataset.root=data/paired_ball --dataset.single_task="squeeze the ball"
# Convert: convert_recorded("data/paired_ball", "data/paired_ball_uth", "paired") (docs/hardware.md).
robot:
  type: unitachand_paired
  id: inspire
  hand_host: 192.168.123.211
  hand_port: 6000
  glove: {host: 0.0.0.0, port: 9870}
teleop:
  type: unitachand_glove
  id: glove
  action_space: hand
  glove: {host: 0.0.0.0, port: 9870}
dataset:
  repo_id: local/unitachand_paired
  root: data/unitachand_paired
  single_task: touch the object
  fps: 40
  episode_time_s: 20
  reset_time_s: 5
  num_episodes: 20
  video: true
  streaming_encoding: true
  encoder_threads: 2
  push_to_hub: false
play_sounds: false
