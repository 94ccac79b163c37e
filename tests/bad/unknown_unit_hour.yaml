# A spelling that is not a unit: `hour` (write h or hr).
sagnac: 1
gyro: BAD-UNIT
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  bias_drift: 10 deg/hour
model:
  noise:
    arw: 0.04 deg/sqrt(h)
