# A rate profile names exactly one kind.
sagnac: 1
gyro: BAD-PROFILE
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
scenes:
  confused:
    sample_rate: 100 Hz
    duration: 1 h
    rate:
      constant: 10 deg/s
      sinusoid: {components: [{amplitude: 10 deg/s, frequency: 1 Hz}]}
model:
  noise:
    arw: 0.04 deg/sqrt(h)
