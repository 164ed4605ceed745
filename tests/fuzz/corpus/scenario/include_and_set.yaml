include: inc.yaml
duration_s: 2
motion:
  - replay: {file: r.csv}
%%
name: base
seed: 3
firmware: logger
board: imu
%%
duration_s=1.5
device.accel.odr_hz=50
motion=[{static: {duration_s: 1}}]
