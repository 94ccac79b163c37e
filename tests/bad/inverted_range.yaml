# Inverted range: the operating temperature range is written high .. low.
sagnac: 1
gyro: BAD-RANGE
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  operating_temperature: 60 degC .. -40 degC
model:
  noise:
    arw: 0.04 deg/sqrt(h)
