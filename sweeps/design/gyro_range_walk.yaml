# Issue #14 §4, gyro range: the cost side. The minute of walking (scenarios/walk.yaml), where no
# range clips, at each IMU-3000 full scale: what a wider range's coarser step costs the fusion.
# Run by emu design-space (docs/design-space.md).
scenario: ../../scenarios/walk.yaml
axes:
  - {key: device.gyro.range_dps, values: [250, 500, 1000, 2000]}
figures: [samples_clipped_gyro, inclination_rmse_deg, max_isr_us, lost_ticks]
