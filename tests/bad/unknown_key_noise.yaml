# Unknown key with a suggestion: British spelling of `quantization`.
sagnac: 1
gyro: TYPO
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    quantisation: 0.14 arcsec
    arw: 0.04 deg/sqrt(h)
