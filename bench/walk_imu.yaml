# Benchmark (issue #12: >= 3 000x emulation, whole command <= 0.1 s): the walk scenario on the IMU board — the logger reading both FIFOs every 0.1 s over 400 kHz I2C.
name: bench_walk_imu
include: ../scenarios/walk.yaml
