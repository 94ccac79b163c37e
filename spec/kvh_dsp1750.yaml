# KVH DSP-1750 — a digital closed-loop fiber-optic gyro with a Δθ output.
#
# Datasheet: KVH "DSP-1750 Fiber Optic Gyro" (single axis), performance table. The datasheet
# section is written in the datasheet's own notation (`±`, `√`, `max`, `1σ`, the Allan
# minimum); its words are quoted in the comments.
#
# Not on the datasheet and marked ILLUSTRATIVE: the angle LSB (the DSP-1750 reports Δθ as a
# 32-bit float; its internal angle resolution is not published) and the internal sampling
# rate behind its 1000 Hz data rate.
sagnac: 1
gyro: DSP-1750
description: Digital closed-loop FOG, delta-theta (incremental angle) output

datasheet:
  range: ±490 deg/s                # "Input rate (max) ±490 °/sec"
  bandwidth: 1 kHz                 # "Bandwidth (-3dB) ≥1000 Hz"
  arw: 0.012 deg/√h max            # "Angle random walk ≤0.012 °/√hr (≤0.7 °/hr/√Hz)"
  bias_instability: {allan_minimum: 0.05 deg/h 1σ}   # "Bias instability ≤0.05 °/hr, 1σ"
  output_data_rate: 1 kHz          # "Data rate 1000 Hz"
  operating_temperature: -40 degC .. 75 degC   # "Operating temperature"

model:
  noise:
    arw: 0.012 deg/sqrt(h)         # N: the datasheet's ARW
    # The datasheet's bias instability read as the Allan minimum: B = 0.05/0.6643 deg/h
    # (`check` compares the two).
    bias_instability: 0.0753 deg/h
    # No `quantization:` — the Δθ register's rounding with the remainder carried is the
    # angle quantization Q = LSB/√12.
  output:
    saturation: true               # clamp at ±490 °/s
    filter: datasheet              # the 1 kHz loop bandwidth, at the internal rate
    digital:
      quantity: delta_theta        # "Δθ (incremental angle)" output
      lsb: 0.02 arcsec             # ILLUSTRATIVE angle LSB
      internal_rate: 5 kHz         # ILLUSTRATIVE internal loop rate
      # Δθ over an output sample is the sum of the internal increments: a moving average over
      # the output interval (times dt), exact for integrate-and-dump.
      decimation: {moving_average: 5}

scenes:
  # "Data rate 1000 Hz": 1 kHz output of a 1 kHz-bandwidth gyro, decimated from 5 kHz.
  rest:
    sample_rate: 1 kHz
    duration: 1 min
    ambient: 25 degC
    seed: 1
  table:
    sample_rate: 1 kHz
    duration: 10 s
    rate: 90 deg/s
    ambient: 25 degC
    seed: 2
