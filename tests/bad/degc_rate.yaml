# degC inside a compound unit: a temperature rate is K/min, not degC/min.
sagnac: 1
gyro: BAD-DEGC
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
scenes:
  warm:
    sample_rate: 10 Hz
    duration: 1 h
    ambient:
      ramp: {from: 20 degC, to: 30 degC, rate: 1 degC/min}
model:
  noise:
    arw: 0.04 deg/sqrt(h)
