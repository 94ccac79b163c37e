# model.spread: a 1σ around a nominal term, in the term's own dimension.
sagnac: 1
gyro: BAD-SPREAD
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
  spread:
    arw: 0.004 deg/h                   # a bias, not an ARW
    rrw: 0.1 deg/h/sqrt(h)             # no nominal rrw
    bias_t: 0.1 deg/h - 0.01 deg/h/K*dT   # a 1σ is never negative
    sf_t: 5 ppm/K*dT                   # no thermal section
