# BROAD's fast-rotation trial 07 (data/broad, Laidig et al. 2021, CC BY 4.0) replayed from its
# optical truth: broad07.csv (t_s, qw..qz, the sensor's attitude in ENU) is written next to this
# file by emu design-space. The base scenario of gyro_range_broad07.yaml.
name: broad07_replay
duration_s: 30
seed: 7
firmware: logger
board: imu
device:
  preset: seed_board
motion:
  - replay: {file: broad07.csv, orientation: sensor_enu, duration_s: 30}
analysis:
  calibration: CALIBRATION
  filter: robust
