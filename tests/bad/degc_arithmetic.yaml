# An absolute temperature in arithmetic: degC alone is affine (a difference is K, or degC
# inside a compound unit such as `ppm/degC`).
sagnac: 1
gyro: BAD-DEGC
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  thermal:
    warmup_time_constant: 600 s
    reference: 20 degC + 5 K
    calibrated_range: -40 degC .. 60 degC
    sf_t: 50 ppm/degC*dT
