# The SF polynomial moves S by more than 10 %: 0.2 %/K over -65 K .. +35 K is -13 % .. +7 %
# (the datasheet meant 0.2 ppm/K^2 or 50 ppm/K).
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
    sf_t: 0.2 %/K*dT
