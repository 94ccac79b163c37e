# Zero where positive is required: the measurement range.
sagnac: 1
gyro: BAD-SIGN
datasheet:
  range: 0 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
