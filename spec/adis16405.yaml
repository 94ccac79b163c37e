# ADIS16405 (Analog Devices) — a digital MEMS IMU; this spec is its z gyro.
#
# Datasheet: ADIS16405 "Triaxial Inertial Sensor with Magnetometer", Rev. B, gyroscope
# specifications and the SMPL_PRD / SENS_AVG register descriptions. The datasheet section is
# written in the datasheet's own notation (`±`, `LSB`, `√`, qualifiers, the Allan minimum);
# its words are quoted in the comments.
#
# Noise model: datasheet values for now. TODO: replace with what `sagnac identify` finds on
# the real recording in ../shared/reference-data/adis16405_static once identification
# handles it (the `ident` work; the recording's ARW reads 2.3-2.6 deg/√h, its Allan
# minimum 0.005-0.008 deg/s).
sagnac: 1
gyro: ADIS16405
description: Digital MEMS gyro (z axis of the ADIS16405 IMU), 14-bit rate register

datasheet:
  range: ±300 deg/s                # "Dynamic range ±300 °/s"
  scale_factor: 20 LSB/(deg/s)     # "Initial sensitivity 0.05 °/s/LSB" = 20 counts per deg/s
  bandwidth: 330 Hz                # "3 dB bandwidth 330 Hz"
  arw: 2 deg/√h typ                # "Angular random walk 2.0 °/√hr" (typical)
  bias_instability: {allan_minimum: 0.007 deg/s 1σ}   # "In-run bias stability 0.007 °/s, 1σ"
  output_data_rate: 819.2 Hz       # "internal sample rate 819.2 SPS" (SMPL_PRD = 0x00)
  operating_temperature: -40 degC .. 85 degC   # "Operating temperature range"

model:
  noise:
    arw: 2 deg/sqrt(h)             # N: the datasheet's ARW
    # The datasheet's "in-run bias stability" is the Allan minimum σmin; the model's B is
    # σmin / 0.6643 = 0.01054 deg/s (`check` compares the two).
    bias_instability: 0.01054 deg/s
  output:
    saturation: true               # the sensor clamps at ±300 °/s = ±6000 counts
    filter: datasheet              # the 330 Hz analog bandwidth, ahead of the sampling
    digital:
      quantity: rate               # GYRO_OUT holds the rate
      lsb: 0.05 deg/s              # 0.05 °/s per LSB
      register_bits: 14            # "14-bit, twos complement"
      internal_rate: 819.2 Hz      # "internal sample rate 819.2 SPS"
      # SENS_AVG: a Bartlett-window FIR, two averaging stages in series; N = 2^M taps per
      # stage, M = 2 by default: a CIC of order 2 and length 4.
      decimation: {cic: {order: 2, length: 4}}

scenes:
  # SMPL_PRD = 0x01 (the default): 819.2 / 2 = 409.6 SPS.
  rest:
    sample_rate: 409.6 Hz
    duration: 10 min
    ambient: 25 degC
    seed: 1
  # SMPL_PRD = 0x07: 819.2 / 8 = 102.4 SPS, the rate nearest the reference recording's
  # nominal 100 Hz. A turn table at 100 °/s.
  table:
    sample_rate: 102.4 Hz
    duration: 2 min
    rate: 100 deg/s
    ambient: 25 degC
    seed: 2
