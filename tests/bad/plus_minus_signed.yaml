# `±` where a signed value is expected: a constant rate is +90 or -90 deg/s, not both.
sagnac: 1
gyro: BAD-PM
datasheet:
  range: ±150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
scenes:
  spin: {sample_rate: 100 Hz, duration: 1 min, rate: ±90 deg/s}
