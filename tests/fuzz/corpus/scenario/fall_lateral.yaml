# A sideways fall from standing, 4 g impact, then lying on the side.
name: fall_lateral
duration_s: 25
seed: 8
firmware: logger
board: imu
motion:
  - static: {duration_s: 5}
  - fall: {duration_s: 12, direction: lateral, impact_g: 4}
  - static: {duration_s: 8, roll_deg: 90}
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
  max_inclination_rmse_deg: 0.5  # measured 0.06 deg
  inclination_beats: [gyro, madgwick]  # measured robust 0.0494 deg, gyro 0.128, madgwick 0.221 (2026-12-17)
