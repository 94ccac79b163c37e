# Wrong type: the datasheet is a mapping, not a single value.
sagnac: 1
gyro: BAD-TYPE
datasheet: 150 deg/s
model:
  noise:
    arw: 0.04 deg/sqrt(h)
