# Negative where positive is required.
sagnac: 1
gyro: BAD-SIGN
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  bandwidth: -450 Hz
model:
  noise:
    arw: 0.04 deg/sqrt(h)
