# Warning only (exit 0): the scene samples at 100 Hz, below twice the 450 Hz output filter.
sagnac: 1
gyro: WARN-ALIAS
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  bandwidth: 450 Hz
model:
  noise:
    arw: 0.04 deg/sqrt(h)
  output:
    filter: datasheet
scenes:
  slow:
    sample_rate: 100 Hz
    duration: 1 h
