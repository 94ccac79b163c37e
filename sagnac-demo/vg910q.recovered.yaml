# VG910Q (JSC "Elektropribor") — the fiber-optic gyro of Stranskyi & Shmyrova,
# "Error model of a fiber-optic gyroscope" (see docs: paper-model.md).
#
# The datasheet section holds the paper's figures exactly. The paper gives no numbers for
# the quantization, bias instability, rate random walk or thermal coefficients: every value
# in `model:` marked ILLUSTRATIVE is a plausible placeholder, not a measurement.
sagnac: 1
gyro: VG910Q
description: Interferometric closed-loop FOG, analog voltage output (paper's test gyro)

datasheet:                               # from the paper
  range: 150 deg/s                       # measured rate range, ±
  scale_factor: 7 mV/(deg/s)             # k(T), analog output
  bandwidth: 450 Hz                      # operating band 0 … 450 Hz
  arw: 0.04 deg/sqrt(h)                  # "angular random drift"
  bias_drift: 10 deg/h                   # zero drift, 1σ
  sf_stability: 0.1 %                    # scale-factor stability, 1σ
  operating_temperature: -40 degC .. 60 degC   # ILLUSTRATIVE (not in the paper)

model:
  noise:  # identified by sagnac demo from static_day
    quantization: 0.14011863355264312 arcsec  # identified by sagnac demo from static_day
    arw: 0.040001664364744616 deg/sqrt(h)  # identified by sagnac demo from static_day
    bias_instability: 0.9958357423604999 deg/h  # identified by sagnac demo from static_day
    rrw: 1.2080894373818416 deg/h/sqrt(h)  # identified by sagnac demo from static_day
    rate_ramp: 0 deg/h/h  # identified by sagnac demo from static_day
    std_err:
      quantization: 1.182023659556061e-4 arcsec  # 1σ standard error
      arw: 1.678273021185801e-5 deg/sqrt(h)  # 1σ standard error
      bias_instability: 0.006835248800664824 deg/h  # 1σ standard error
      rrw: 0.15371446152223658 deg/h/sqrt(h)  # 1σ standard error
  turn_on:                               # run-to-run draws, 1σ (match the datasheet)
    bias: 10 deg/h
    scale_factor: 0.1 %
  thermal:  # eq. 7-8 — fitted by sagnac demo from thermal_chamber
    warmup_time_constant: 600 s
    reference: 25 degC
    calibrated_range: -40 degC .. 59.976 degC  # fitted by sagnac demo from thermal_chamber
    # dT = T - reference, in K; Tdot in K/s (write K/min, the unit is converted)
    bias_t: [14.005648863830455 deg/h, 0.09137330450728008 deg/h/K, -8.935802923887527e-4 deg/h/K^2, 6.609812313074444e-5 deg/h/K^3]  # fitted by sagnac demo from thermal_chamber
    bias_tdot: [0, 1.0370586559798138 deg/h/(K/min)]  # fitted by sagnac demo from thermal_chamber
    sf_t: [-1758.265620532213 ppm, 49.843552150674185 ppm/K, 0.2014796517715061 ppm/K^2, -0.00993881604717435 ppm/K^3]  # fitted by sagnac demo from thermal_chamber
    sf_tdot: [0, 20.11641314046521 ppm/(K/min)]  # fitted by sagnac demo from thermal_chamber
    std_err:
      bias_t: [2.776234397575835 deg/h, 0.017561766756474726 deg/h/K, 4.924247413978105e-4 deg/h/K^2, 9.402699902047312e-6 deg/h/K^3]  # 1σ standard error
      bias_tdot: [0, 0.4343452890101812 deg/h/(K/min)]  # 1σ standard error
      sf_t: [0.5933549392984387 ppm, 0.030266548641694643 ppm/K, 0.001056915979219019 ppm/K^2, 2.1710975945576863e-5 ppm/K^3]  # 1σ standard error
      sf_tdot: [0, 0.27195337619327714 ppm/(K/min)]  # 1σ standard error
  output:
    saturation: true                     # clamp at ±range·S0 = ±1.05 V

scenes:
  # A day on a fixed base at constant ambient (the paper's Allan records).
  static_day:
    sample_rate: 100 Hz
    duration: 24 h
    rate: static
    ambient: 20 degC
    seed: 1

  # Thermal-chamber calibration run on a rate table. Rate steps cycle through both signs;
  # the chamber soaks at both extremes and ramps at ±1 and ±2 K/min, so a calibration can
  # separate the temperature term from the temperature-rate term.
  thermal_chamber:
    sample_rate: 10 Hz
    duration: 12 h
    rate:
      steps:
        dwell: 10 min
        rates: [0 deg/s, 10 deg/s, -10 deg/s, 50 deg/s, -50 deg/s,
                100 deg/s, -100 deg/s, 150 deg/s, -150 deg/s]
    ambient:
      soak_cycle:
        low: -40 degC
        high: 60 degC
        soak: 1 h
        ramps: [1 K/min, -1 K/min, 2 K/min, -2 K/min]
    seed: 2

  # Flight-like manoeuvres: sinusoids summing to 100 deg/s peak; the cabin warms up.
  ins_flight:
    sample_rate: 400 Hz
    duration: 2 h
    rate:
      sinusoid:
        offset: 0 deg/s
        components:
          - {amplitude: 60 deg/s, frequency: 0.05 Hz}
          - {amplitude: 30 deg/s, frequency: 0.3 Hz, phase: 90 deg}
          - {amplitude: 10 deg/s, frequency: 2 Hz, phase: 45 deg}
    ambient:
      ramp: {from: 15 degC, to: 35 degC, over: 2 h}
    seed: 3
