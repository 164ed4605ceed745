# How far can the accelerometer's clock run fast or slow before the logger loses data? A grid:
# 9 clock errors x 2 seeds of walk.yaml (its full minute) (emu sweep sweeps/clock_drift.yaml; docs/sweeps.md).
scenario: ../scenarios/walk.yaml
set: {duration_s: 60}
axes:
  - {key: device.accel.clock_ppm, range: [-100000, 300000], steps: 9}
  - {key: seed, values: [1, 2]}
figures: [fifo_accel_margin, fifo_accel_overflows, lost_ticks, max_isr_us, sleep_fraction, mean_current_ma,
          battery_life_h, inclination_rmse_deg]
