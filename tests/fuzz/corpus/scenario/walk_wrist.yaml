# The walk with the logger on the left wrist: 5 s standing, 50 s walking at 105 steps/min with the arm swinging, 5 s standing.
name: walk_wrist
duration_s: 60
seed: 42
firmware: logger           # the seed's logger (firmware/app), storing to flash
board: imu
device:
  preset: seed_board       # the seed's measured offsets, scale factors and clock errors
  accel_bus: mcu           # jumpers J2/J3 at 1-2: the accelerometer on the MCU's I2C2
  accel: {odr_hz: 100, range_g: 2}
  gyro: {rate_hz: 100, range_dps: 250}
  flash: {timing: typical}
mount: {roll_deg: 0, pitch_deg: 0, yaw_deg: 0}
motion:
  - static: {duration_s: 5}
  - walk: {duration_s: 50, cadence_spm: 105, placement: wrist, side: left}
  - static: {duration_s: 5}
host:                      # what the PC sends over the UART, and when
  - {at_s: 0.5, send: "\0r"}
analysis:                  # the PC side: decode, calibrate, fuse, score (docs/scenarios.md)
  calibration: calibration/seed_board.json   # measured by emu results from calib_*.yaml
  filter: robust
expect:
  fifo_overflows: 0
  accel_max_fill: 13        # 11-12 samples per 0.1 s tick with the seed's +10 % accelerometer clock
  min_samples_per_tick: 8   # the seed: 9 gyro, 11 accelerometer samples per tick
  max_samples_per_tick: 12
  max_isr_us: 15000         # the logger reads both FIFOs and programs the flash in its ISR
  min_sleep_fraction: 0.75
  flash_hazards: 0
  i2c_violations: 0
  brown_outs: 0
  findings_errors: 0
  max_pc_lost_ticks: 0           # the PC side decodes every tick
  max_inclination_rmse_deg: 1.5  # the full minute measured 0.29 deg; cut to 8 s (emu check in CI) 1.04
  inclination_beats: [gyro, madgwick]  # measured robust 0.294 deg, gyro 0.582, madgwick 2.11 (2026-12-17)
