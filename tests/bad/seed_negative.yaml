# A scene seed is an unsigned 64-bit integer.
sagnac: 1
gyro: BAD-SEED
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
scenes:
  rest:
    sample_rate: 100 Hz
    duration: 1 h
    seed: -1
