# A coefficient with the wrong unit: the linear term of b_T is per K, here it is not.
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
    bias_t: 0.5 deg/h + 0.08 deg/h*dT
