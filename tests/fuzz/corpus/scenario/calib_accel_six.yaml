# The seed's accelerometer calibration (section 5.2): six static orientations, each axis along +g and -g, 20 s each.
name: calib_accel_six
duration_s: 150
seed: 14
firmware: logger
board: imu
motion:
  - static: {duration_s: 20, roll_deg: 0, pitch_deg: 90}     # x up (reads +1 g on x)
  - static: {duration_s: 25, roll_deg: 0, pitch_deg: -90}    # x down
  - static: {duration_s: 25, roll_deg: 90, pitch_deg: 0}     # y up (reads +1 g on y)
  - static: {duration_s: 25, roll_deg: -90, pitch_deg: 0}    # y down
  - static: {duration_s: 25, roll_deg: 0, pitch_deg: 0}      # z up (face up)
  - static: {duration_s: 30, roll_deg: 180, pitch_deg: 0}    # z down (face down)
expect:
  fifo_overflows: 0
  accel_max_fill: 13        # 11-12 samples per 0.1 s tick with the seed's +10 % accelerometer clock
  max_isr_us: 15000         # the logger reads both FIFOs and programs the flash in its ISR
  min_sleep_fraction: 0.75
  flash_hazards: 0
  i2c_violations: 0
  brown_outs: 0
  findings_errors: 0
  max_pc_lost_ticks: 0           # the PC side decodes every tick
