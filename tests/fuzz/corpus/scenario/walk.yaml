# The default: a minute with the logger on the waist — 5 s standing, 50 s walking at 105 steps/min, 5 s standing.
name: walk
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
  - walk: {duration_s: 50, cadence_spm: 105, placement: waist}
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
  max_inclination_rmse_deg: 0.5  # measured 0.29 deg (robust, calibrated; gyro-only 0.62 over this minute)
  max_pc_lost_ticks: 0           # the PC side decodes every tick
  inclination_beats: [gyro, madgwick]  # measured robust 0.29 deg, gyro 0.615, madgwick 0.861 (2026-12-17)
