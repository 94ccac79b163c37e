# A noise intensity is never negative (0 means the term is absent).
sagnac: 1
gyro: BAD-SIGN
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    rrw: -1.25 deg/h/sqrt(h)
