# The datasheet's Allan minimum entered as the model's B: the model's floor is 0.6643·B,
# 34 % below the datasheet's (B = 0.007 deg/s / 0.6643 = 37.94 deg/h).
sagnac: 1
gyro: WARN-BI
datasheet:
  range: ±300 deg/s
  scale_factor: 7 mV/(deg/s)
  bias_instability: {allan_minimum: 0.007 deg/s}
model:
  noise:
    bias_instability: 25.2 deg/h
