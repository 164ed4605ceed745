# Rehabilitation test: three sit-to-stand and stand-to-sit cycles with the logger on the trunk.
name: sit_stand
duration_s: 60
seed: 9
firmware: logger
board: imu
motion:
  - static: {duration_s: 5}
  - sit_to_stand: {duration_s: 3}
  - static: {duration_s: 5}
  - stand_to_sit: {duration_s: 3}
  - static: {duration_s: 5}
  - sit_to_stand: {duration_s: 3}
  - static: {duration_s: 5}
  - stand_to_sit: {duration_s: 3}
  - static: {duration_s: 5}
  - sit_to_stand: {duration_s: 3}
  - static: {duration_s: 5}
  - stand_to_sit: {duration_s: 3}
  - static: {duration_s: 12}
analysis:                  # the PC side: decode, calibrate, fuse, score (docs/scenarios.md)
  calibration: calibration/seed_board.json   # measured by emu results from calib_*.yaml
  filter: robust
expect:
  fifo_overflows: 0
  accel_max_fill: 13        # 11-12 samples per 0.1 s tick with the seed's +10 % accelerometer clock
  max_isr_us: 15000         # the logger reads both FIFOs and programs the flash in its ISR
  min_sleep_fraction: 0.75
  flash_hazards: 0
  i2c_violations: 0
  brown_outs: 0
  findings_errors: 0
  max_inclination_rmse_deg: 0.5  # measured 0.05 deg
  inclination_beats: [gyro, madgwick]  # measured robust 0.0664 deg, gyro 0.408, madgwick 0.621 (2026-12-17)
