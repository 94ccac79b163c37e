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
  noise:
    quantization: 0.14 arcsec            # Q — ILLUSTRATIVE
    arw: 0.04 deg/sqrt(h)                # N — the datasheet value
    bias_instability: 1 deg/h            # B — ILLUSTRATIVE (flat floor 0.1 s .. 1e4 s)
    rrw: 1.25 deg/h/sqrt(h)              # K — ILLUSTRATIVE
    rate_ramp: 0 deg/h/h                 # R — none
  turn_on:                               # run-to-run draws, 1σ (match the datasheet)
    bias: 10 deg/h
    scale_factor: 0.1 %
  thermal:                               # eq. 7-8 — all coefficients ILLUSTRATIVE
    warmup_time_constant: 600 s
    reference: 25 degC
    calibrated_range: -40 degC .. 60 degC
    # dT = T - reference, in K; Tdot in K/s (write K/min, the unit is converted)
    bias_t: 0.5 deg/h + 0.08 deg/h/K*dT - 2e-3 deg/h/K^2*dT^2 + 5e-5 deg/h/K^3*dT^3
    bias_tdot: 1.5 deg/h/(K/min)*Tdot
    sf_t: 50 ppm/K*dT + 0.2 ppm/K^2*dT^2 - 0.01 ppm/K^3*dT^3
    sf_tdot: 20 ppm/(K/min)*Tdot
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
