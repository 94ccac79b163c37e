# A range where one value is expected.
sagnac: 1
gyro: BAD-RANGE
datasheet:
  range: -150 deg/s .. 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
