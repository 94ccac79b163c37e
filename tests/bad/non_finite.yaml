# A non-finite number: 1e999 overflows to infinity.
sagnac: 1
gyro: BAD-NUMBER
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  bias_drift: 1e999 deg/h
model:
  noise:
    arw: 0.04 deg/sqrt(h)
