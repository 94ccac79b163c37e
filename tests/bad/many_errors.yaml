# Every problem is reported at once, in file order.
sagnac: 1
gyro: MANY
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  bandwidth: 450 rad
model:
  noise:
    arw: 10 deg/h
    bias_instabilty: 1 deg/h
  turn_on:
    bias: -10 deg/h
scenes:
  rest:
    sample_rate: 0 Hz
    duration: 1 h
