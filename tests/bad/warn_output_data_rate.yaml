# A scene sampled faster than the digital gyro's output data rate.
sagnac: 1
gyro: WARN-ODR
datasheet:
  range: ±490 deg/s
  scale_factor: 7 mV/(deg/s)
  output_data_rate: 1 kHz
model:
  noise:
    arw: 0.012 deg/√h
scenes:
  fast: {sample_rate: 2 kHz, duration: 1 s}
