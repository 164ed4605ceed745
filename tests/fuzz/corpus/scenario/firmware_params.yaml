name: firmware_params
duration_s: 2
firmware: {name: logger, params: {accel_odr_hz: 200, gyro_dlpf_hz: 98, flash_write: page_per_sample, erase_at_start: true}}
device:
  accel: {range_g: 4}
