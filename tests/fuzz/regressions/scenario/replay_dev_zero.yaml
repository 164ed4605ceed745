name: z
duration_s: 1
firmware: logger
board: imu
motion:
  - replay: {file: /dev/zero, rate_hz: 100}
