# The self-test firmware on the self-test board: banner, echo, an I2C register write, an SPI JEDEC read and the LED every 0.1 s, asleep in between.
name: selftest
duration_s: 10
seed: 1
board: selftest
firmware: selftest
host:
  - {at_s: 0.5, send: "\0hello"}   # "\0" wakes the sleeping UART (U1MODE.WAKE), then the text is echoed
expect:
  min_sleep_fraction: 0.95
  max_isr_us: 200
  uart_framing_errors: 0
  findings_errors: 0
