# Record until the flash is full (the gyro region fills at about 5826 s here): the logger stops cleanly, sends FULL and puts the sensors in standby.
# Then the PC asks for the transfer: all 8 MiB at 9600 baud, about 2.4 h more of simulated time (the run goes on until END arrives).
name: full_flash
duration_s: 7500
seed: 16
firmware: logger
board: imu
motion:
  - walk: {duration_s: 3600, cadence_spm: 100, placement: waist}
  - static: {duration_s: 3900}
host:
  - {at_s: 6000, send: "\0t"}  # "\0" wakes the sleeping UART (U1MODE.WAKE), "t" starts the transfer
analysis:                  # the PC side: decode, calibrate, fuse, score (docs/scenarios.md)
  calibration: calibration/seed_board.json   # measured by emu results from calib_*.yaml
  filter: robust
expect:
  fifo_overflows: 0         # once the flash is full the logger stops and puts the sensors in standby
  accel_max_fill: 13        # 11-12 samples per 0.1 s tick with the seed's +10 % accelerometer clock
  max_isr_us: 15000         # the logger reads both FIFOs and programs the flash in its ISR
  min_sleep_fraction: 0.35   # the transfer (8000 s of the 14 000) waits in Idle, not Sleep: the UART needs its clock
  flash_hazards: 0
  i2c_violations: 0
  brown_outs: 0
  findings_errors: 0
  max_flash_fill: 1
  uart_framing_errors: 0
  uart_overruns: 0
  max_pc_lost_ticks: 0           # the 9600-baud transfer arrives whole: every CRC good
  inclination_beats: [gyro, madgwick]  # measured robust 0.06 deg, gyro 21.8, madgwick 0.62 over the 97 min the flash holds (2026-12-17)
