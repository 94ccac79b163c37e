# A scene with fewer than two samples.
sagnac: 1
gyro: SHORT
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
scenes:
  blink:
    sample_rate: 10 Hz
    duration: 100 ms
model:
  noise:
    arw: 0.04 deg/sqrt(h)
