#!/usr/bin/env python3
"""allantools in-process timing for the whole-process comparison (BENCHMARKS.md §5b).

Usage: inprocess.py FILE.npy RATE_HZ [REPS]   prints the median wall and CPU seconds of
np.load + allantools.oadev(data_type='freq', taus='octave') over REPS runs (after a warm-up),
and the deviations as JSON on the last line (to check sagnac's to 1e-9).
"""
import json
import statistics
import sys
import time

import allantools
import numpy as np


def main():
    path, rate = sys.argv[1], float(sys.argv[2])
    reps = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    walls, cpus = [], []
    res = None
    for i in range(reps + 1):
        w0, c0 = time.perf_counter(), time.process_time()
        y = np.load(path)
        res = allantools.oadev(y, rate=rate, data_type="freq", taus="octave")
        if i > 0:
            walls.append(time.perf_counter() - w0)
            cpus.append(time.process_time() - c0)
    print(f"wall median {statistics.median(walls):.4f} min {min(walls):.4f} max {max(walls):.4f}; "
          f"cpu median {statistics.median(cpus):.4f} min {min(cpus):.4f} max {max(cpus):.4f}")
    taus, devs = res[0], res[1]
    print(json.dumps({"tau": list(map(float, taus)), "dev": list(map(float, devs))}))


if __name__ == "__main__":
    main()
