# Wrong type: step rates are a list, and a quantity is not a mapping.
sagnac: 1
gyro: BAD-LIST
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
scenes:
  table:
    sample_rate: 100 Hz
    duration: 1 h
    rate:
      steps: {dwell: 10 min, rates: 10 deg/s}
