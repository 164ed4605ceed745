# An hour asleep on a board that goes wrong: an I2C bus lock-up, the gyro losing its supply, a flash page that will not program, a firmware hang the watchdog ends, a brown-out, a noisy cable. Every loss is exactly what its fault costs.
# The logger (with its recovery) records through all of it; the PC then asks for the log over a
# cable with bit errors (BER 2e-7 to the PC) and keeps every LOG2 block whose CRC holds. The
# losses, tick by tick (tests/cli/test_faulty_night.cpp recomputes each from the faults and the
# Timer1 period, 3277/32768 s):
#   i2c_scl_low 0.5 s: the 5 ticks whose ISR falls in it, and the one after (the parts
#     configured again): 6
#   sensor_off gyro 5 s: the 50 gyro ticks in it, and the one after (configured again): 51
#   flash_program_fail 0.3 s: every page program fails, so the 3 ticks in it are never
#     committed (each is tried again at the next page): 3
#   firmware_hang, brown_out: no numbered tick is lost (each restart is a gap of unknown
#     length, and the reset's event record says which reset it was)
#   uart_bit_errors: the ticks whose bytes lie in a LOG2 block that did not arrive intact (seed 7:
#     eight blocks, 41 ticks of one sensor or the other)
#   60 + 41 = 101
name: faulty_night
duration_s: 3600
seed: 7
firmware: logger
board: imu
motion:
  - lie_down: {duration_s: 5}
  - sleep: {duration_s: 3590, posture: supine, turns_per_hour: 3, plm_per_hour: 20}
  - get_up: {duration_s: 5}
host:
  - {at_s: 0.5, send: "\0r"}
  - {at_s: 3500, send: "\0t"}     # stop and send the log: about 66 min at 9600 baud
faults:
  - {kind: i2c_scl_low, from_s: 600.09, to_s: 600.59}              # a sensor holds SCL2 low
  - {kind: sensor_off, target: gyro, from_s: 1200.03, to_s: 1205.03}  # the gyro loses its own supply
  - {kind: flash_program_fail, from_s: 1800.06, to_s: 1800.36}      # every page program fails
  - {kind: firmware_hang, at_s: 2400.03}                           # main's loop stuck: the watchdog resets
  - {kind: brown_out, at_s: 3000.03, min_v: 1.5, fall_v_per_s: 100, rise_v_per_s: 100}
  - {kind: uart_bit_errors, from_s: 3500, ber: 2e-7}              # the cable to the PC, during the transfer
analysis:
  source: uart              # what the PC received over the noisy cable, not the flash image
  calibration: calibration/seed_board.json
  filter: robust
expect:
  fifo_overflows: 551           # the FIFOs fill while the bus is held, the gyro is off, the firmware hangs or restarts
  max_isr_us: 15000
  flash_hazards: 12             # the failed page programs of the 3 ticks (each read back, tried at the next page)
  brown_outs: 1
  findings_errors: 1            # the brown-out (the hang the watchdog ends is a warning)
  max_lost_ticks: 101           # exactly: 60 from the faults on the board, 41 from the cable
  min_lost_ticks: 101
