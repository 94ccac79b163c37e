# Dimension mismatch with a hint: 10 deg/h is a bias, not an angle random walk.
sagnac: 1
gyro: BAD-ARW
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 10 deg/h
