# Unknown key with no close match: list the keys that are allowed.
sagnac: 1
gyro: TYPO
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  weight: 1.2 kg
model:
  noise:
    arw: 0.04 deg/sqrt(h)
