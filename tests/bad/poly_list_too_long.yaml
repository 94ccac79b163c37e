# Polynomial degree too high, list form: b_Tdot is linear in Tdot (two coefficients).
sagnac: 1
gyro: BAD-POLY
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  thermal:
    warmup_time_constant: 600 s
    reference: 25 degC
    calibrated_range: -40 degC .. 60 degC
    bias_tdot: [0 deg/h, 1.5 deg/h/(K/min), 0.1 deg/h/(K/min)^2]
