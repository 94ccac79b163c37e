# A tactical-grade FOG IMU with MEMS accelerometers, after the KVH 1750 IMU (three DSP-1750
# fiber-optic gyros and three MEMS accelerometers in one housing).
#
# Gyro figures: KVH "DSP-1750" datasheet (the gyros of the 1750 IMU), as in kvh_dsp1750.yaml.
# Accelerometer figures: from memory of the KVH "1750 IMU" datasheet, accelerometer table
# (±10 g version): "Bias instability ≤0.05 mg (1σ)", "Velocity random walk ≤0.12 mg/√Hz".
# UNVERIFIED: the datasheet itself was not found in the public sources searched (KVH's 1775
# IMU manual, which lists ±10 g and ±25 g accelerometer versions of that IMU, and
# driver/calibration repositories); the values are of the size of MEMS accelerometers in
# tactical IMUs (e.g. Xsens MTi-1: 0.03 mg bias instability, 120 µg/√Hz). Treat the
# accelerometer noise as illustrative until checked against the datasheet.
#
# Marked ILLUSTRATIVE: every value the datasheets do not publish — the angle LSB, the
# factory-residual misalignments, cross-axis terms, fixed biases and scale-factor errors
# (what a calibration would find on one unit) and the gyros' g-sensitivity. They are of the
# size tactical IMUs are specified to (sub-mrad alignment, 100 ppm, ~1 deg/h/g).
sagnac: 1
gyro: TFOG-IMU
description: Tactical FOG IMU, three closed-loop FOGs and three MEMS accelerometers

datasheet:                         # the three gyros share it
  range: ±490 deg/s                # "Input rate (max) ±490 °/sec"
  bandwidth: 1 kHz                 # "Bandwidth (-3dB) ≥1000 Hz"
  arw: 0.012 deg/√h max            # "Angle random walk ≤0.012 °/√hr"
  bias_instability: {allan_minimum: 0.05 deg/h 1σ}   # "Bias instability ≤0.05 °/hr, 1σ"
  output_data_rate: 1 kHz          # "Data rate 1000 Hz"
  operating_temperature: -40 degC .. 75 degC

model:                             # each gyro axis, unless `imu.gyro.per_axis` says otherwise
  noise:
    arw: 0.012 deg/sqrt(h)
    bias_instability: 0.0753 deg/h # B = 0.05 deg/h / 0.6643 (the Allan minimum)
  turn_on:
    bias: 0.5 deg/h                # ILLUSTRATIVE run-to-run repeatability
  output:
    saturation: true
    digital:
      quantity: delta_theta
      lsb: 0.02 arcsec             # ILLUSTRATIVE angle LSB

imu:
  axes: [x, y, z]
  gyro:
    bias: [1.2 deg/h, -0.8 deg/h, 0.5 deg/h]              # ILLUSTRATIVE fixed biases
    scale_factor_error: [120 ppm, -80 ppm, 60 ppm]        # ILLUSTRATIVE
    misalignment:                                         # ILLUSTRATIVE, axis toward axis
      {xy: 0.3 mrad, xz: -0.2 mrad, yx: 0.25 mrad, yz: 0.15 mrad, zx: -0.1 mrad, zy: 0.2 mrad}
    g_sensitivity:                                        # ILLUSTRATIVE, deg/h per g
      - [1 deg/h/g, 0.2 deg/h/g, 0]
      - [0, -0.8 deg/h/g, 0.3 deg/h/g]
      - [0.1 deg/h/g, 0, 0.6 deg/h/g]
    per_axis:
      z: {turn_on: {bias: 0.8 deg/h}}                     # ILLUSTRATIVE: a noisier z gyro
  accel:
    range: ±10 g                   # ±10 g version (UNVERIFIED for the 1750, see the header)
    noise:
      vrw: 0.12 mg/√Hz             # UNVERIFIED "Velocity random walk ≤0.12 mg/√Hz"
      bias_instability: 0.0753 mg  # UNVERIFIED: B = 0.05 mg / 0.6643 ("≤0.05 mg, 1σ")
    turn_on:
      bias: 0.3 mg                 # ILLUSTRATIVE
      scale_factor: 100 ppm        # ILLUSTRATIVE
    bias: [2 mg, -1.5 mg, 0.8 mg]                         # ILLUSTRATIVE fixed biases
    scale_factor_error: [300 ppm, -250 ppm, 150 ppm]      # ILLUSTRATIVE
    misalignment: {xy: 0.5 mrad, xz: 0.4 mrad, yz: -0.3 mrad}   # ILLUSTRATIVE
    cross_axis: {yx: 0.1 %, zx: -0.05 %, zy: 0.08 %}      # ILLUSTRATIVE

scenes:
  rest:                            # level (+z up) on a bench at 45° N: the Earth rate, 1 g on z
    sample_rate: 1 kHz
    duration: 1 min
    attitude: +z up
    latitude: 45 deg
    ambient: 25 degC
    seed: 1
  calibration:                     # the 12 static positions, then each axis up and down on a
    sample_rate: 100 Hz            # rate table turning at +60 and -60 deg/s: 24 dwells of 100 s
    profile: {twelve_position: {dwell: 100 s, table_rate: 60 deg/s}}
    latitude: 45 deg
    ambient: 25 degC
    seed: 2
  six_attitudes:                   # ±x, ±y, ±z up at rest: the g-sensitivity shows as ±G·g
    sample_rate: 100 Hz
    duration: 600 s
    rate: {steps: {dwell: 100 s, rates: [{+x: 0 deg/s}, {-x: 0 deg/s}, {+y: 0 deg/s}, {-y: 0 deg/s}, {+z: 0 deg/s}, {-z: 0 deg/s}]}}
    ambient: 25 degC
    seed: 3
