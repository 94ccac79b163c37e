# A decimal comma from a European datasheet.
sagnac: 1
gyro: BAD-NUMBER
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  arw: 0,04 deg/sqrt(h)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
