# A noise spread over a third of its nominal value clips units at zero: a warning.
sagnac: 1
gyro: WIDE-SPREAD
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
  spread:
    arw: 0.02 deg/sqrt(h)
