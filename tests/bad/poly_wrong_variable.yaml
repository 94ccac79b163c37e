# Wrong variable: the temperature polynomial uses Tdot.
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
    bias_t: 0.5 deg/h + 1.5 deg/h/(K/min)*Tdot
