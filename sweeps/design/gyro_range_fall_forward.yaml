# Issue #14 §4, gyro range: the forward fall (scenarios/fall_forward.yaml, 30 s) at each IMU-3000
# full scale (DLPF_FS.FS_SEL). Run by emu design-space (docs/design-space.md).
scenario: ../../scenarios/fall_forward.yaml
axes:
  - {key: device.gyro.range_dps, values: [250, 500, 1000, 2000]}
figures: [samples_clipped_gyro, inclination_rmse_deg, max_isr_us, lost_ticks]
