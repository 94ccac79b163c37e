# degC inside a compound unit: a temperature coefficient is per K, not per degC.
sagnac: 1
gyro: BAD-DEGC
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  thermal:
    warmup_time_constant: 600 s
    reference: 25 degC
    calibrated_range: -40 degC .. 60 degC
    sf_t: 50 ppm/degC*dT
