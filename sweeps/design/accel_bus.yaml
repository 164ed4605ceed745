# Issue #14 §4, the aux jumper: 20 s of walk.yaml with the MMA8451Q on the MCU's I2C2 (J2/J3 1-2)
# or read by the IMU-3000's aux master into the gyro FIFO (J2/J3 2-3). Run by emu design-space
# (docs/design-space.md), which also reads each point's summary.json for the bus and ISR time.
scenario: ../../scenarios/walk.yaml
set: {duration_s: 20}
axes:
  - {key: device.accel_bus, values: [mcu, gyro_aux]}
figures: [max_isr_us, sleep_fraction, mean_current_ma, battery_life_h, fifo_gyro_margin_bytes, lost_ticks,
          inclination_rmse_deg]
