# Unbalanced parentheses: `(deg/s` is never closed.
sagnac: 1
gyro: BAD-PAREN
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s
model:
  noise:
    arw: 0.04 deg/sqrt(h)
