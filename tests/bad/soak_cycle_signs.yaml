# Soak-cycle ramps must alternate up and down.
sagnac: 1
gyro: BAD-SOAK
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
scenes:
  chamber:
    sample_rate: 10 Hz
    duration: 12 h
    ambient:
      soak_cycle:
        low: -40 degC
        high: 60 degC
        soak: 1 h
        ramps: [1 K/min, 1 K/min]
model:
  noise:
    arw: 0.04 deg/sqrt(h)
