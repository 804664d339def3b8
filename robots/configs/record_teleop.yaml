# Teleoperated robot episodes: the glove drives the RealMan arm (flange pose) and the Inspire hand.
#   lerobot-record --config_path=robots/configs/record_teleop.yaml \
#     --dataset.repo_id=local/grasp_cup --dataset.root=data/grasp_cup --dataset.single_task="grasp the cup"
# Addresses: docs/hardware.md. Add a camera with
#   --robot.cameras="{front: {type: opencv, index_or_path: 0, width: 640, height: 480, fps: 30}}"
robot:
  type: realman_inspire
  id: rm65_inspire
  arm_host: 192.168.1.18
  arm_port: 8080
  arm_model: RM65
  hand_host: 192.168.123.211
  hand_port: 6000
  action_space: eef
teleop:
  type: unitachand_glove
  id: glove
  action_space: eef
  glove: {host: 0.0.0.0, port: 9870}
dataset:
  repo_id: local/unitachand_teleop
  root: data/unitachand_teleop
  single_task: grasp the object
  fps: 40
  episode_time_s: 30
  reset_time_s: 10
  num_episodes: 20
  video: true
  streaming_encoding: true  # saves in well under a second (else the robot watchdog trips while saving)
  encoder_threads: 2
  push_to_hub: false
play_sounds: false
