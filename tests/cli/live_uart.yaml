# The logger on a wearer walking, for the live-UART tests (tests/cli/test_live_uart.cpp): a PC
# program or a person at picocom sends the commands while it runs (emu run --uart). No expect:
# the commands stop, erase and restart the recording, so the scenario's figures are theirs.
name: live_uart
duration_s: 30
seed: 3
firmware: logger
board: imu
motion:
  - walk: {duration_s: 30, cadence_spm: 105, placement: waist}
host:
  - {at_s: 0.5, send: "\0r"}
analysis:
  calibration: ../../scenarios/calibration/seed_board.json
  filter: robust
