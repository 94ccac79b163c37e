# The smallest useful spec: a gyro with angle random walk only.
# `sagnac`, `gyro`, `datasheet.range` and `datasheet.scale_factor` are required;
# every model term left out is absent (zero), and there is no thermal model.
sagnac: 1
gyro: ARW-only

datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)

model:
  noise:
    arw: 0.04 deg/sqrt(h)

scenes:
  rest:
    sample_rate: 100 Hz
    duration: 1 h
