# Issue #14 §4, gyro range: BROAD's fast-rotation trial 07 replayed (broad07_replay.yaml) at each
# IMU-3000 full scale. emu design-space copies this file and the scenario into its work folder
# and writes broad07.csv there from data/broad/07_undisturbed_fast_rotation_B.cols.gz.
scenario: broad07_replay.yaml
axes:
  - {key: device.gyro.range_dps, values: [250, 500, 1000, 2000]}
figures: [samples_clipped_gyro, inclination_rmse_deg, max_isr_us, lost_ticks]
