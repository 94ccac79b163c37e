# Bad unit: `deg` takes no SI prefix (mdeg is not a unit; write 1e-3 deg or mrad).
sagnac: 1
gyro: BAD-PREFIX
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    quantization: 0.7 mdeg
