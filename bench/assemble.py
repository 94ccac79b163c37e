#!/usr/bin/env python3
"""Assembles BENCHMARKS.md from the section files bench/run.sh wrote (usage: OUT_DIR TARGET).

Adds the header and the goals summary (numbers read from the sections' tables) and keeps a
"## Scenes: full vs pruned" section of the existing TARGET (another engineer's) verbatim.
"""
import re
import sys

KEEP = "## Scenes: full vs pruned"


def cells(md, *keys):
    """Cells of the first table row containing every key."""
    for line in md.splitlines():
        if line.startswith("|") and all(k in line for k in keys):
            return [c.strip() for c in line.strip().strip("|").split("|")]
    return None


def kept(target):
    try:
        text = open(target).read()
    except FileNotFoundError:
        return ""
    i = text.find(KEEP)
    if i < 0:
        return ""
    rest = text[i + len(KEEP):]
    m = re.search(r"^## ", rest, re.M)
    return text[i:i + len(KEEP) + (m.start() if m else len(rest))].rstrip() + "\n"


def num(s):
    m = re.search(r"[-+0-9.e]+", s or "")
    try:
        return float(m.group(0)) if m else float("nan")
    except ValueError:
        return float("nan")


def main():
    out, target = sys.argv[1], sys.argv[2]
    sec = {k: open(f"{out}/{k}.md").read() for k in ["1", "2", "4", "5", "6"]}
    goals = []
    r = cells(sec["2"], "spec/vg910q.yaml", "static_day")
    if r:
        ratio = num(r[8])
        goals.append(f"| pruned static-scene simulator of spec/vg910q.yaml within 2× of the floor "
                     f"| pruned ÷ floor = {r[8]} ({r[5]} ns vs {r[6].split('/')[-1].strip()} ns "
                     f"for {r[2].split('→')[-1]} draws) | {'met' if ratio <= 2 else 'missed'} |")
    r = cells(sec["5"], "| 1e+07")
    if r:
        ratio, rel = num(r[4]), num(r[7])
        ok = ratio >= 10 and rel <= 1e-9
        goals.append(f"| OADEV ≥ 10× faster than allantools at ≤ 1e-9 relative, 1e7 samples "
                     f"| {r[4]} (CPU time, 1 thread), max relative difference {r[7]} "
                     f"| {'met' if ok else 'missed'} |")
    r = cells(sec["6"], "| 24h | pruned")
    if r:
        total = num(r[10])
        goals.append(f"| 24 h at 1 kHz: simulate + all-octave OADEV + identify < 10 s wall "
                     f"| {r[10]} s ({r[7]} + {r[8]} + {r[9]} s), peak RSS {r[11]} MB "
                     f"| {'met' if total < 10 else 'missed'} |")
    with open(target, "w") as f:
        f.write("# Benchmarks: speed against error\n\n"
                "Regenerate everything with **`bash bench/run.sh`** (from the repository root; "
                "`SKIP_7D=1` skips the 7-day run). It builds `bench/` (`sagnac-bench`, release "
                "profile), runs each section, compares with allantools in a /tmp virtual "
                "environment and rewrites this file; the criterion benches "
                "(`cargo bench -p sagnac-runtime`) time the same kernels interactively. Every "
                "table states its machine and command; times are medians of at least 5 runs "
                "unless a row says otherwise. The machine is a shared 2-vCPU VM: single-thread "
                "figures are thread CPU time (robust to other processes' load), multi-thread and "
                "end-to-end figures wall time, and the load average at measurement is printed "
                "with each table. The user-facing summary is docs/accuracy.md.\n\n"
                "## Goals\n\n| goal | measured | |\n|---|---|---|\n")
        f.write("\n".join(goals) + "\n\n")
        for k in ["1", "2", "4", "5", "6"]:
            f.write(sec[k].rstrip() + "\n\n")
        f.write(KEPT)


if __name__ == "__main__":
    KEPT = kept(sys.argv[2])
    main()
