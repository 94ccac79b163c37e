# IMU scenes with one problem per scene.
sagnac: 1
gyro: IMU
datasheet: {range: 490 deg/s, scale_factor: 1 V/(deg/s)}
model:
  noise: {arw: 0.012 deg/sqrt(h)}
imu:
  axes: [x, y, z]
scenes:
  face: {sample_rate: 100 Hz, duration: 1 min, attitude: +w up}
  tilt: {sample_rate: 100 Hz, duration: 1 min, attitude: {roll: 10 deg, pitch: 100 deg}}
  pole: {sample_rate: 100 Hz, duration: 1 min, latitude: 95 deg}
  wobble:
    sample_rate: 100 Hz
    duration: 1 min
    rate: {sinusoid: {components: [{amplitude: 10 deg/s, frequency: 1 Hz}]}}
    latitude: 45 deg
  table:
    sample_rate: 100 Hz
    duration: 1 min
    rate: {steps: {dwell: 10 s, rates: [{+z: 10 deg/s}, {+q: 10 deg/s}, 10 deg/s]}}
  named: {sample_rate: 100 Hz, profile: ten_position}
  twice: {sample_rate: 100 Hz, duration: 1 h, profile: twelve_position}
  slow: {sample_rate: 100 Hz, profile: {six_position: {dwell: 10 s, table_rate: -1 deg/s}}}
