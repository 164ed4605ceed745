# A forward fall while walking: pre-fall stumble, descent, a 3.5 g impact (clipped by the +-2 g accelerometer), lying still.
name: fall_forward
duration_s: 30
seed: 7
firmware: logger
board: imu
motion:
  - walk: {duration_s: 10, cadence_spm: 100, placement: waist}
  - fall: {duration_s: 12, direction: forward, impact_g: 3.5}
  - static: {duration_s: 8, pitch_deg: -90}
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
  max_inclination_rmse_deg: 2    # measured 1.10 deg; roll is undefined face down (pitch near -90), inclination is not
  inclination_beats: [gyro, madgwick]  # measured robust 0.186 deg, gyro 0.376, madgwick 1.1 (2026-12-17)
