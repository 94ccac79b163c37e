# The same key twice in one mapping.
sagnac: 1
gyro: DUP
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
    arw: 0.05 deg/sqrt(h)
