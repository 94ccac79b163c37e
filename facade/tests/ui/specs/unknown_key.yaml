sagnac: 1
gyro: BadKey
datasheet:
  range: 150 deg/s
  scale_factr: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
