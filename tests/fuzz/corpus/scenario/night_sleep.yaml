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
  max_inclination_rmse_deg: 0.2  # measured 0.061 deg over the 1 h 37 min the flash holds (2026-12-23)
  # Measured robust 0.061, gyro 19.0, madgwick 0.064 deg (2026-12-23). Before that day's fix of the
  # still-run alignment (the first Timer1 interrupt, one tick period late) every filter was scored
  # 0.1 s late and paid 0.1 s x the rate of each turn in the bed: robust 0.225, madgwick 0.198.
  inclination_beats: [gyro, madgwick]
