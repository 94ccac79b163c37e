# A format version this sagnac does not read.
sagnac: 2
gyro: FUTURE
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
