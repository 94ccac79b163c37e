# Polynomial degree too high: b_T is at most cubic in dT (eq. 8).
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
    bias_t: 0.5 deg/h + 0.08 deg/h/K*dT + 1e-8 deg/h/K^4*dT^4
