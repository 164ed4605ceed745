# Eight hours asleep with turns and periodic limb movements: longer than the flash holds at 100 Hz (about 1 h 57 min, seed 3.3).
name: night_sleep
duration_s: 28800
seed: 10
firmware: logger
board: imu
motion:
  - lie_down: {duration_s: 5}
  - sleep: {duration_s: 28790, posture: supine, turns_per_hour: 3, plm_per_hour: 20}
  - get_up: {duration_s: 5}
analysis:                  # the PC side: decode, calibrate, fuse, score (docs/scenarios.md)
  calibration: calibration/seed_board.json   # measured by emu results from calib_*.yaml
  filter: robust
expect:
  fifo_overflows: 0         # once the flash is full the logger stops and puts the sensors in standby
  accel_max_fill: 13        # 11-12 samples per 0.1 s tick with the seed's +10 % accelerometer clock
  max_isr_us: 15000         # the logger reads both FIFOs and programs the flash in its ISR
  min_sleep_fraction: 0.75
  flash_hazards: 0
  i2c_violations: 0
  brown_outs: 0
  findings_errors: 0
  max_inclination_rmse_deg: 1    # measured 0.22 deg over 8 h
  # Measured robust 0.225 deg, gyro 19.0, madgwick 0.198 over the 1 h 37 min the flash holds
  # (2026-12-17): robust is better while still (0.03 against 0.06 deg per 10 min) but worse in the
  # brief startles (9.2 against 8.2 deg at their peak), and loses to Madgwick overall, so this
  # scenario claims only the gyro; beating Madgwick here is issue #11's open part.
  inclination_beats: [gyro]
