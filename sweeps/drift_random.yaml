# Both sensors' clock errors at once, 16 seeded random points (the same 16 on every machine).
scenario: ../scenarios/walk.yaml
set: {duration_s: 5}
random: {samples: 16, seed: 2024}
axes:
  - {key: device.accel.clock_ppm, range: [-50000, 50000]}
  - {key: device.gyro.clock_ppm, range: [-50000, 50000]}
  - {key: seed, range: [1, 1000], int: true}
