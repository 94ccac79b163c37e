# A single-gyro spec's scene with an IMU's attitude and latitude.
sagnac: 1
gyro: G
datasheet: {range: 490 deg/s, scale_factor: 1 V/(deg/s)}
model:
  noise: {arw: 0.012 deg/sqrt(h)}
scenes:
  rest:
    sample_rate: 100 Hz
    duration: 1 min
    attitude: +z up
    latitude: 45 deg
