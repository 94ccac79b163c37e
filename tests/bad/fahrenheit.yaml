# Fahrenheit is not a unit here.
sagnac: 1
gyro: BAD-UNIT
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  operating_temperature: -40 degF .. 140 degF
model:
  noise:
    arw: 0.04 deg/sqrt(h)
