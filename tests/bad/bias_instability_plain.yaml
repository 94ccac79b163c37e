# A datasheet bias instability without its convention: ADI's "in-run bias stability" is the
# Allan deviation's minimum (B = min / 0.6643), other makers state B itself.
sagnac: 1
gyro: BAD-BI
datasheet:
  range: ±300 deg/s
  scale_factor: 7 mV/(deg/s)
  bias_instability: 0.007 deg/s
model:
  noise:
    arw: 2 deg/√h
