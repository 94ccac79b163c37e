sagnac: 1
gyro: IMU
datasheet: {range: 490 deg/s, scale_factor: 1 V/(deg/s)}
model: {}
imu:
  axes: [x, x, z]
