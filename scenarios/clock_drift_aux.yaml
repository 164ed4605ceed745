# The walk again with the accelerometer on the gyro's aux bus (J2/J3 at 2-3): one clock paces both sensors, so the 9/11 samples-per-tick drift goes away.
name: clock_drift_aux
include: walk.yaml
device:
  accel_bus: gyro_aux      # the logger reads the accelerometer through the gyro (its parameter accel_bus)
