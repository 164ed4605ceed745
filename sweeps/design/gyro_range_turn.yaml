# Issue #14 §4, gyro range: fast turns (turn_fast.yaml: 300, 600 and 1200 °/s) at each IMU-3000
# full scale. Run by emu design-space (docs/design-space.md).
scenario: turn_fast.yaml
axes:
  - {key: device.gyro.range_dps, values: [250, 500, 1000, 2000]}
figures: [samples_clipped_gyro, inclination_rmse_deg, max_isr_us, lost_ticks]
