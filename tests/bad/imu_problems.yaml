# An IMU section with one problem per line.
sagnac: 1
gyro: IMU
datasheet: {range: 490 deg/s, scale_factor: 1 V/(deg/s)}
model:
  noise: {arw: 0.012 deg/sqrt(h)}
imu:
  axes: [x, y, z]
  gyro:
    bias: [1 deg/h, 2 deg/h]
    misalignment: {xy: 0.1 mrad, xx: 0.2 mrad, yz: 1 deg/h}
    g_sensitivity: [[1 deg/h/g, 0, 0], [0, 2 deg/s/g, 0], [0, 0, 1 deg/h/g]]
    cross_axis: 0.5 %
    per_axis:
      w: {turn_on: {bias: 1 deg/h}}
      y: {noise: {arw: 10 deg/h}}
  accel:
    range: ±10 g
    noise: {vrw: 0.12 mg/√Hz}
    scale_factor_error: [300 ppm, 0.5, 0]
    per_axis:
      z: {turn_on: {bias: -1 mg}, noise: {vrw: 0.12 mg}}
