# Bad unit: `h` takes no SI prefix (kh is not a unit; write 1000 h or 3.6e6 s).
sagnac: 1
gyro: BAD-PREFIX
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
scenes:
  long: {sample_rate: 1 Hz, duration: 2 kh}
