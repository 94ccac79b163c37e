# Every construct of the spec language once (a reference, not a real gyro: the numbers are
# illustrative). See spec/vg910q.yaml for the paper's gyro.
sagnac: 1
gyro: FOG-full
description: Every construct of the sagnac spec language

datasheet:
  range: 400 deg/s
  scale_factor: 20 mV/(deg/s)
  bandwidth: 300 Hz
  arw: 0.02 deg/sqrt(h)
  bias_drift: 0.5 deg/h
  sf_stability: 200 ppm
  operating_temperature: -40 degC .. 71 degC

model:
  noise:
    quantization: 0.05 arcsec
    arw: 1.2 deg/h/sqrt(Hz)           # = 0.02 deg/sqrt(h): same dimension, converted
    bias_instability:                 # map form: value plus generator settings
      value: 0.05 deg/h
      window: 0.01 s .. 1e5 s         # τ window of the flat floor
      sections_per_decade: 3
    rrw: 0.01 deg/h/sqrt(h)
    rate_ramp: 0.002 deg/h/h
    gauss_markov:                     # first-order Gauss-Markov terms, file order
      - {sigma: 0.1 deg/h, correlation_time: 100 s}
      - sigma: 0.02 deg/h
        correlation_time: 1 h
  turn_on:
    bias: 0.5 deg/h
    scale_factor: 200 ppm
  thermal:
    warmup_time_constant: 15 min
    reference: 20 degC
    calibrated_range: -30 degC .. 60 degC
    bias_t: [0.1 deg/h, 0.01 deg/h/K, 0, -1e-6 deg/h/K^3]    # list form; a bare 0 is a zero
    bias_tdot: [0 deg/h, 0.3 deg/h/(K/min)]
    sf_t: 10 ppm/K*dT - 0.05 ppm/K^2*dT^2                    # degree 2 of at most 3
    sf_tdot: "5 ppm/(K/min) * Tdot"                          # quoted strings work too
  output:
    saturation: false
    adc_resolution: 0.1 mV
    filter: datasheet                 # the datasheet bandwidth (300 Hz), first order

scenes:
  at_rest:                            # rate: static, ambient: a constant temperature
    sample_rate: 1 kHz
    duration: 10 min
    rate: static
    ambient: 25 degC
  spin:                               # a constant rate; ambient ramp with a rate and a start
    sample_rate: 1 kHz
    duration: 20 min
    rate: 90 deg/s
    ambient:
      ramp: {from: 20 degC, to: 30 degC, rate: 1 K/min, start: 2 min}
    seed: 18446744073709551615        # any u64
  spin_map:                           # the same constant rate in map form
    sample_rate: 1 kHz
    duration: 1 min
    rate: {constant: -90 deg/s}
    ambient: {constant: 0 degC}
  table_steps:
    sample_rate: 1 kHz
    duration: 5 min
    rate:
      steps: {dwell: 30 s, rates: [0 deg/s, 100 deg/s, -100 deg/s]}
    ambient:
      soak_cycle:
        low: -30 degC
        high: 60 degC
        soak: 20 s
        ramps: [-90 K/min, 90 K/min]  # starts at `high` because the first ramp falls
        start: high
  manoeuvre:
    sample_rate: 2 kHz
    duration: 1 min
    rate:
      sinusoid:
        offset: 5 deg/s
        components:
          - {amplitude: 200 deg/s, frequency: 0.5 Hz, phase: 1 rad}
          - {amplitude: 50 deg/s, frequency: 3 Hz}
    ambient:
      ramp: {from: 30 degC, to: 10 degC, over: 1 min}
  recorded:                           # CSV profiles, paths relative to this file
    sample_rate: 1 kHz
    duration: 80 s
    rate:
      csv: {file: profiles/turntable.csv, time: t_s, value: rate_dps, unit: deg/s}
    ambient:
      csv: {file: profiles/hangar.csv, time_unit: min, unit: degC}
    seed: 7
