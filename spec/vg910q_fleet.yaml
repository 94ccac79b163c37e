# The VG910Q of spec/vg910q.yaml as a fleet: the same datasheet and nominal model, plus the
# unit-to-unit spread a Monte-Carlo campaign draws (`sagnac mc`, docs/monte-carlo.md). The
# spread values are ILLUSTRATIVE, like the model's thermal coefficients.
sagnac: 1
gyro: VG910Q
description: VG910Q fleet (nominal model of spec/vg910q.yaml with unit-to-unit spread)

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
  spread:                                # unit to unit, 1σ, drawn once per unit — ILLUSTRATIVE
    arw: 0.004 deg/sqrt(h)               # ±10 % of N
    bias_instability: 0.1 deg/h
    rrw: 0.1 deg/h/sqrt(h)
    bias_t: 0.2 deg/h + 0.01 deg/h/K*dT  # each unit's own thermal bias
    sf_t: 5 ppm/K*dT

scenes:
  # An hour on a fixed base at constant ambient: the heading error of a static alignment.
  static_hour:
    sample_rate: 100 Hz
    duration: 1 h
    rate: static
    ambient: 20 degC
    seed: 1
