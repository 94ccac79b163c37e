# `±` on an absolute temperature: -40 .. 40 degC, or 233.15 K ± 40 K? Write the range out.
sagnac: 1
gyro: BAD-PM
datasheet:
  range: ±150 deg/s
  scale_factor: 7 mV/(deg/s)
  operating_temperature: ±40 degC
model:
  noise:
    arw: 0.04 deg/sqrt(h)
