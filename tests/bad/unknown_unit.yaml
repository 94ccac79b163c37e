# Unknown unit, with a suggestion (arcsek → arcsec).
sagnac: 1
gyro: BAD-UNIT
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    quantization: 0.14 arcsek
