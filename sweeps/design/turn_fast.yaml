# Fast turns on the spot, logger on a waist that slopes 20° (so a turn about the vertical is
# felt on the gyro's x and z axes, and a clipped rate tilts the fused gravity direction):
# turns at 300, 600 and 1200 °/s, each a half turn or more, with rests between.
# The base scenario of sweeps/design/gyro_range_turn.yaml (emu design-space, docs/design-space.md).
name: turn_fast
duration_s: 14
seed: 11
firmware: logger
board: imu
device:
  preset: seed_board
mount: {roll_deg: 0, pitch_deg: 20, yaw_deg: 0}
motion:
  - static: {duration_s: 3}
  - rotate: {axis: z, waveform: constant, rate_dps: 300, duration_s: 1.2, rise_s: 0.2}
  - static: {duration_s: 2}
  - rotate: {axis: z, waveform: constant, rate_dps: 600, duration_s: 0.8, rise_s: 0.15}
  - static: {duration_s: 2}
  - rotate: {axis: z, waveform: constant, rate_dps: -1200, duration_s: 0.5, rise_s: 0.1}
  - static: {duration_s: 3}
analysis:
  calibration: ../../scenarios/calibration/seed_board.json
  filter: robust
