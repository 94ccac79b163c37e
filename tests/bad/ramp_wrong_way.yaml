# A ramp whose rate points away from its end temperature.
sagnac: 1
gyro: BAD-RAMP
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
scenes:
  cool:
    sample_rate: 10 Hz
    duration: 1 h
    ambient:
      ramp: {from: 35 degC, to: 15 degC, rate: 1 K/min}
model:
  noise:
    arw: 0.04 deg/sqrt(h)
