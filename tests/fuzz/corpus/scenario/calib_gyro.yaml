# The seed's gyro calibration (section 5.3): 20 s static for the offsets, then known rotations about each axis.
name: calib_gyro
duration_s: 50
seed: 15
firmware: logger
board: imu
motion:
  - static: {duration_s: 20}
  - rotate: {duration_s: 10, axis: x, waveform: sine, amplitude_deg: 45, freq_hz: 0.5}
  - rotate: {duration_s: 10, axis: y, waveform: sine, amplitude_deg: 45, freq_hz: 0.5}
  - rotate: {duration_s: 10, axis: z, waveform: sine, amplitude_deg: 45, freq_hz: 0.5}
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
