# A CSV rate profile with a bad number on line 4 and time going backwards on line 5.
sagnac: 1
gyro: BAD-CSV
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
scenes:
  recorded:
    sample_rate: 100 Hz
    duration: 10 s
    rate:
      csv: {file: bad_profile.csv, unit: deg/s}
model:
  noise:
    arw: 0.04 deg/sqrt(h)
