# Issue #14 §4, accelerometer ODR x tick period: 20 s of walk.yaml at each MMA8451Q output data
# rate (CTRL_REG1.DR) and Timer1 period (PR1 1637, 3276, 6552: ticks of 0.05, 0.1, 0.2 s).
# Run by emu design-space (docs/design-space.md).
scenario: ../../scenarios/walk.yaml
set: {duration_s: 20}
axes:
  - {key: device.accel.odr_hz, values: [50, 100, 200, 400]}
  - {key: firmware.params.tick_pr1, values: [1637, 3276, 6552]}
figures: [fifo_accel_margin, fifo_accel_overflows, fifo_gyro_margin_bytes, fifo_gyro_overflows, max_isr_us,
          sleep_fraction, mean_current_ma, battery_life_h, lost_ticks, inclination_rmse_deg]
