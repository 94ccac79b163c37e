"""The VG910Q `static_day` scene (24 h at 100 Hz) simulated with numpy + scipy, term for term
as the spec's whole model defines it: the baseline `sagnac sim` is timed against (bench/run.sh).

    python bench/numpy_sim/sim.py OUT.npy [HOURS] [RATE_HZ]

Terms (math-reference §1, the values of spec/vg910q.yaml): quantization Q (differenced white
angle), ARW N (white rate), RRW K (Brownian walk, interval-averaged: end points plus a bridge
draw), bias instability B as 16 first-order Gauss–Markov sections placed as the runtime places
them (Tc from tau_lo/19 to 6.3·tau_hi, 2 per decade, σ_j² = B²·ln10/(2π)) and filtered with
`scipy.signal.lfilter` from a stationary start, turn-on bias and scale-factor draws, the
thermal lag and polynomials at the scene's constant 20 °C, saturation. The output has the six
columns of `sagnac sim` (t, true rate, ambient, gyro temperature, u, saturated). numpy's
generator (PCG64 + its ziggurat), so the samples are not sagnac's: the statistics are.
"""

import sys

import numpy as np
from scipy.signal import lfilter

DEG = np.pi / 180.0
ARCSEC = DEG / 3600.0
HOUR = 3600.0


def main() -> None:
    out = sys.argv[1]
    hours = float(sys.argv[2]) if len(sys.argv) > 2 else 24.0
    fs = float(sys.argv[3]) if len(sys.argv) > 3 else 100.0
    dt = 1.0 / fs
    n = int(round(hours * HOUR * fs))
    rng = np.random.default_rng(1)

    q = 0.14 * ARCSEC
    arw = 0.04 * DEG / np.sqrt(HOUR)
    b = 1.0 * DEG / HOUR
    k = 1.25 * DEG / HOUR / np.sqrt(HOUR)
    s0 = 7e-3 / DEG  # V per rad/s

    # Quantization: Q/dt · (w[k+1] − w[k]).
    w = rng.standard_normal(n + 1)
    noise = (q / dt) * np.diff(w)
    # ARW.
    noise += (arw / np.sqrt(dt)) * rng.standard_normal(n)
    # RRW: b[k+1] = b[k] + K√dt·w1, mean over the interval (b[k] + b[k+1])/2 + K√(dt/12)·w2.
    ends = np.concatenate(([0.0], np.cumsum(k * np.sqrt(dt) * rng.standard_normal(n))))
    noise += 0.5 * (ends[:-1] + ends[1:]) + k * np.sqrt(dt / 12.0) * rng.standard_normal(n)
    # Bias instability: GM sections over the spec's window 0.1 s .. 1e4 s.
    per_decade = 2.0
    tc_min, tc_max = 0.1 / 19.0, 6.3 * 1e4
    count = int(np.ceil(per_decade * np.log10(tc_max / tc_min) - 1e-9)) + 1
    sigma = b * np.sqrt(np.log(10.0) / (np.pi * per_decade))
    for j in range(count):
        tc = tc_min * 10.0 ** (j / per_decade)
        phi = np.exp(-dt / tc)
        drive = sigma * np.sqrt(-np.expm1(-2.0 * dt / tc))
        x0 = sigma * rng.standard_normal()
        x, _ = lfilter([drive], [1.0, -phi], rng.standard_normal(n), zi=[phi * x0])
        noise += x

    # Turn-on draws, thermal lag (e = T_e − T, e[0] = 0) and polynomials at 20 °C.
    bias_on = 10.0 * DEG / HOUR * rng.standard_normal()
    sf_on = 1e-3 * rng.standard_normal()
    t = np.arange(n) * dt
    t_amb = np.full(n, 293.15)
    tau = 600.0
    phi_l = np.exp(-dt / tau)
    gamma = -np.expm1(-dt / tau) / (dt / tau)
    e = lfilter([0.0, gamma], [1.0, -phi_l], np.diff(t_amb, prepend=t_amb[0]))
    temp = t_amb - e
    tdot = e / tau
    d = temp - 298.15
    r = tdot * 60.0  # K/min
    bias = bias_on + DEG / HOUR * (0.5 + 0.08 * d - 2e-3 * d**2 + 5e-5 * d**3 + 1.5 * r)
    scale = s0 * (1.0 + sf_on)
    scale = scale * (1.0 + 1e-6 * (50.0 * d + 0.2 * d**2 - 0.01 * d**3 + 20.0 * r))
    omega = np.zeros(n)
    u = scale * omega + s0 * (bias + noise)
    u_max = abs(s0) * 150.0 * DEG
    saturated = np.abs(u) > u_max
    u = np.clip(u, -u_max, u_max)

    table = np.column_stack(
        (t, omega / DEG, t_amb - 273.15, temp - 273.15, u, saturated.astype(np.float64))
    )
    np.save(out, table)


if __name__ == "__main__":
    main()
