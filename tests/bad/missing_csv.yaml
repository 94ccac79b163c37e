# A CSV profile that does not exist.
sagnac: 1
gyro: BAD-CSV
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
scenes:
  recorded:
    sample_rate: 100 Hz
    duration: 10 s
    ambient:
      csv: {file: no_such_profile.csv, unit: degC}
model:
  noise:
    arw: 0.04 deg/sqrt(h)
