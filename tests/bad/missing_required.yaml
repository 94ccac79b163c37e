# Missing required key: the datasheet has no scale factor.
sagnac: 1
gyro: INCOMPLETE
datasheet:
  range: 150 deg/s
  bandwidth: 450 Hz
model:
  noise:
    arw: 0.04 deg/sqrt(h)
