#!/usr/bin/env python3
"""OADEV at octave tau: sagnac against allantools on the same .npy files (BENCHMARKS.md §5).

Usage: compare.py SAGNAC_BENCH_BINARY OUT.md [N ...]   (default N: 1e6 1e7)

For each N it writes /tmp/sagnac-oadev-N.npy (seeded white rate noise plus a random walk,
f64, dt = 1 ms), times allantools.oadev(data_type='freq', taus='octave') five times (median
of process CPU time and of wall time), runs `sagnac-bench oadev` on the same file (which
times sagnac the same way and writes its values as JSON) and prints a Markdown table: time
ratio and the largest relative difference of the deviations at the common taus.
"""
import json
import os
import statistics
import subprocess
import sys
import time

import allantools
import numpy as np

DT = 1e-3
REPS = 5


def make(n, path):
    rng = np.random.default_rng(20261212)
    white = rng.standard_normal(n)
    walk = np.cumsum(rng.standard_normal(n)) * 3e-3
    y = (white + walk + 10.0).astype(np.float64)  # an offset, as a gyro on a rate table
    np.save(path, y)


def time_allantools(y):
    cpu, wall, res = [], [], None
    res = allantools.oadev(y, rate=1.0 / DT, data_type="freq", taus="octave")  # warm-up
    for _ in range(REPS):
        c0, w0 = time.process_time(), time.perf_counter()
        res = allantools.oadev(y, rate=1.0 / DT, data_type="freq", taus="octave")
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    return statistics.median(cpu), statistics.median(wall), res


def main():
    binary, out = sys.argv[1], sys.argv[2]
    sizes = [int(float(a)) for a in sys.argv[3:]] or [1_000_000, 10_000_000]
    rows = []
    for n in sizes:
        path = f"/tmp/sagnac-oadev-{n}.npy"
        make(n, path)
        y = np.load(path)
        cpu, wall, (taus, devs, _errs, _ns) = time_allantools(y)
        js = f"/tmp/sagnac-oadev-{n}.json"
        subprocess.run([binary, "oadev", path, repr(DT), js], check=True)
        with open(js) as f:
            s = json.load(f)
        ours = {p["m"]: p for p in s["points"]}
        ms = np.rint(np.asarray(taus) / DT).astype(int)
        common = [(m, d) for m, d in zip(ms, devs) if m in ours]
        rel = max(abs(ours[m]["dev"] / d - 1.0) for m, d in common)
        rel_strided = max(abs(ours[m]["dev_strided"] / d - 1.0) for m, d in common)
        ci_growth = max(p["ci_width_strided"] / p["ci_width"] - 1.0 for p in s["points"])
        rows.append((n, len(common), len(s["points"]), cpu, wall, s, rel, rel_strided, ci_growth))
        os.remove(js)
    load = open("/proc/loadavg").read().split()[:3]
    with open(out, "w") as f:
        w = f.write
        w("## 5. OADEV against allantools\n\n")
        w(f"Machine: {cpu_name()}, {os.cpu_count()} cores; load average {' '.join(load)} "
          "after the runs.\n")
        w("Command: `bench/allantools/compare.py` (run by `bench/run.sh`): allantools "
          f"{allantools_version()} with numpy {np.__version__} in a /tmp venv "
          "(`allantools.oadev(y, rate=1000, data_type='freq', taus='octave')`, which includes "
          "its mean-removing cumulative sum) against sagnac's `Theta::from_rate` + "
          "`deviations(Oadev, octave)` on the same .npy file (white noise + random walk + "
          "offset 10, f64). Medians of 5 runs after a warm-up. CPU = process CPU time "
          "(allantools, single-threaded numpy) or thread CPU time (sagnac, 1 thread); the "
          "machine is shared, so CPU times are the comparable single-thread figures; the wall "
          "ratio sets sagnac's default 2 threads against allantools under the same load.\n\n")
        w("| N | τ compared (sagnac τ) | allantools CPU s (wall) | sagnac 1 thread CPU s (wall) "
          "| CPU ratio | sagnac 2 threads wall s | wall ratio, 2 threads | sagnac + CIs (EDF, noise id), 2 threads wall s "
          "| max rel. difference |\n|---|---|---|---|---|---|---|---|---|\n")
        for n, nc, nt, cpu, wall, s, rel, _rs, _cg in rows:
            w(f"| {n:.0e} | {nc} ({nt}) | {cpu:.3g} ({wall:.3g}) | {s['oadev_1thread_cpu_s']:.3g} "
              f"({s['oadev_1thread_wall_s']:.3g}) | {cpu / s['oadev_1thread_cpu_s']:.3g}× "
              f"| {s['oadev_2threads_wall_s']:.3g} | {wall / s['oadev_2threads_wall_s']:.3g}× "
              f"| {s['allan_with_ci_2threads_wall_s']:.3g} "
              f"| {rel:.2e} |\n")
        w("\nStrided overlap (difference every m/8 samples), 2 threads, against the fully "
          "overlapping OADEV: speed against confidence-interval width (Greenhall EDF with the "
          "stride, noise type by lag-1 autocorrelation at each τ).\n\n")
        w("| N | full 2 threads wall s | strided 2 threads wall s | speed-up | max relative "
          "difference to allantools | largest growth of the 1σ CI width |\n|---|---|---|---|---|---|\n")
        for n, _nc, _nt, _cpu, _wall, s, _rel, rs, cg in rows:
            w(f"| {n:.0e} | {s['oadev_2threads_wall_s']:.3g} | {s['strided_2threads_wall_s']:.3g} "
              f"| {s['oadev_2threads_wall_s'] / s['strided_2threads_wall_s']:.3g}× | {rs:.2e} "
              f"| {cg * 100:.2g} % |\n")
        w("\n")


def cpu_name():
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "unknown CPU"


def allantools_version():
    try:
        from importlib.metadata import version
        return version("allantools")
    except Exception:
        return "?"


if __name__ == "__main__":
    main()
