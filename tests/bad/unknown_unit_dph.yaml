# A datasheet shorthand that is not a unit: `dph` (write deg/h).
sagnac: 1
gyro: BAD-UNIT
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  bias_drift: 10 dph
model:
  noise:
    arw: 0.04 deg/sqrt(h)
