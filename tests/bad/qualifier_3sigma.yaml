# A 3σ figure where the datasheet key is 1σ: divide by 3.
sagnac: 1
gyro: BAD-SIGMA
datasheet:
  range: ±150 deg/s
  scale_factor: 7 mV/(deg/s)
  bias_drift: 6 deg/h 3σ
model:
  noise:
    arw: 0.04 deg/sqrt(h)
