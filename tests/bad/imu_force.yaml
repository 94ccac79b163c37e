# IMU flights with one specific-force problem per scene.
sagnac: 1
gyro: IMU
datasheet: {range: 490 deg/s, scale_factor: 1 V/(deg/s)}
model:
  noise: {arw: 0.012 deg/sqrt(h)}
imu:
  axes: [x, y, z]
scenes:
  rate: {sample_rate: 100 Hz, duration: 1 min, specific_force: {x: 0 g, y: 0 g, z: 10 deg/s}}
  two: {sample_rate: 100 Hz, duration: 1 min, specific_force: {x: 0 g, z: 1 g}}
  w: {sample_rate: 100 Hz, duration: 1 min, specific_force: {x: 0 g, y: 0 g, z: 1 g, w: 1 g}}
  beat: {sample_rate: 100 Hz, duration: 1 min, specific_force: {x: 0 g, y: 0 g, z: {mean: 1 g, amplitude: 0.5 g}}}
  huge: {sample_rate: 100 Hz, duration: 1 min, specific_force: {x: 0 g, y: 0 g, z: 1000 g}}
  slow: {sample_rate: 100 Hz, duration: 1 min, specific_force: {x: 0 g, y: 0 g, z: {amplitude: 1 g, frequency: -1 Hz}}}
  cal: {sample_rate: 100 Hz, profile: six_position, specific_force: {x: 0 g, y: 0 g, z: 1 g}}
