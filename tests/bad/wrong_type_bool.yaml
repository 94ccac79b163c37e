# Wrong type: `saturation` is true or false.
sagnac: 1
gyro: BAD-BOOL
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
  output:
    saturation: 150 deg/s
