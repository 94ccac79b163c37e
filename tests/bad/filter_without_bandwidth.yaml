# `filter: datasheet` with no datasheet bandwidth to take the corner from.
sagnac: 1
gyro: BAD-FILTER
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
  output:
    filter: datasheet
