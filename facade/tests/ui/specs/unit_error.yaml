sagnac: 1
gyro: BadUnit
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 10 deg/h
