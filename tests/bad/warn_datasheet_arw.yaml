# Warning only (exit 0): the model's ARW is 50 % above the datasheet's.
sagnac: 1
gyro: WARN-ARW
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  arw: 0.04 deg/sqrt(h)
model:
  noise:
    arw: 0.06 deg/sqrt(h)
