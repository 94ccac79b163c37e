# A qualifier is datasheet metadata; the model takes plain values.
sagnac: 1
gyro: BAD-QUALIFIER
datasheet:
  range: ±150 deg/s
  scale_factor: 7 mV/(deg/s)
  arw: 0.012 deg/sqrt(h) max
model:
  noise:
    arw: 0.012 deg/sqrt(h) max
