# Unknown key with a suggestion: `datashet` for `datasheet` (and then it is missing).
sagnac: 1
gyro: TYPO
datashet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
