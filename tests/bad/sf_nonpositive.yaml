# The SF polynomial makes S <= 0 inside the operating range: -3 %/K at dT = +35 K
# (60 degC against the 25 degC reference) is -105 %.
sagnac: 1
gyro: BAD-SF
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  operating_temperature: -40 degC .. 60 degC
model:
  thermal:
    warmup_time_constant: 600 s
    reference: 25 degC
    calibrated_range: -40 degC .. 60 degC
    sf_t: -3 %/K*dT
