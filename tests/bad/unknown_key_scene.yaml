# Unknown key in a scene, with a suggestion (and the required key is then missing).
sagnac: 1
gyro: TYPO
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
scenes:
  rest:
    sampel_rate: 100 Hz
    duration: 1 h
