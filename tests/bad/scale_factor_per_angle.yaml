# Dimension mismatch: a scale factor is volts per angular rate, not per angle.
sagnac: 1
gyro: BAD-SF
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/deg
model:
  noise:
    arw: 0.04 deg/sqrt(h)
