# The seed's CMG experiment (section 6.5): a 0.5 Hz sinusoidal rotation about the y axis (pitch), 30 degrees.
name: cmg_pitch
duration_s: 40
seed: 13
firmware: logger
board: imu
motion:
  - static: {duration_s: 5}
  - rotate: {duration_s: 30, axis: y, waveform: sine, amplitude_deg: 30, freq_hz: 0.5}
  - static: {duration_s: 5}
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
  min_pitch_corr: 0.996          # the seed's Table 6.1 figures as limits (measured 0.99999)
  max_pitch_rel_rms_pct: 6.5     # measured 0.3 %
  max_inclination_rmse_deg: 0.5  # measured 0.07 deg
  inclination_beats: [gyro, madgwick]  # measured robust 0.0562 deg, gyro 0.162, madgwick 0.853 (2026-12-17)
