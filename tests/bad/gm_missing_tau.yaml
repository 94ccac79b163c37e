# A Gauss-Markov term without its correlation time.
sagnac: 1
gyro: BAD-GM
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    gauss_markov:
      - {sigma: 0.1 deg/h, correlation_time: 100 s}
      - {sigma: 0.02 deg/h}
