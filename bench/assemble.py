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


def svg(path, title, xlabel, ylabel, series):
    """A log-log scatter/line plot as plain SVG. series: [(name, colour, [(x, y, label)])]."""
    import math
    pts = [(x, y) for _, _, ps in series for x, y, _ in ps if x > 0 and y > 0]
    if not pts:
        return False
    lx = [math.log10(x) for x, _ in pts]
    ly = [math.log10(y) for _, y in pts]
    x0, x1 = math.floor(min(lx)), math.ceil(max(lx))
    y0, y1 = math.floor(min(ly)), math.ceil(max(ly))
    x1, y1 = max(x1, x0 + 1), max(y1, y0 + 1)
    W, H, L, R, T, B = 640, 420, 70, 170, 40, 50

    def X(v):
        return L + (math.log10(v) - x0) / (x1 - x0) * (W - L - R)

    def Y(v):
        return H - B - (math.log10(v) - y0) / (y1 - y0) * (H - T - B)

    o = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
         f'font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<text x="{W / 2}" y="20" text-anchor="middle" font-size="14">{title}</text>']
    for e in range(x0, x1 + 1):
        x = L + (e - x0) / (x1 - x0) * (W - L - R)
        o.append(f'<line x1="{x}" y1="{T}" x2="{x}" y2="{H - B}" stroke="#ddd"/>')
        o.append(f'<text x="{x}" y="{H - B + 16}" text-anchor="middle">1e{e}</text>')
    for e in range(y0, y1 + 1):
        y = H - B - (e - y0) / (y1 - y0) * (H - T - B)
        o.append(f'<line x1="{L}" y1="{y}" x2="{W - R}" y2="{y}" stroke="#ddd"/>')
        o.append(f'<text x="{L - 6}" y="{y + 4}" text-anchor="end">1e{e}</text>')
    o.append(f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">{xlabel}</text>')
    o.append(f'<text x="16" y="{(T + H - B) / 2}" text-anchor="middle" '
             f'transform="rotate(-90 16 {(T + H - B) / 2})">{ylabel}</text>')
    for i, (name, colour, ps) in enumerate(series):
        ps = [(x, y, lab) for x, y, lab in ps if x > 0 and y > 0]
        if len(ps) > 1:
            d = " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y, _ in ps)
            o.append(f'<polyline points="{d}" fill="none" stroke="{colour}"/>')
        for x, y, lab in ps:
            o.append(f'<circle cx="{X(x):.1f}" cy="{Y(y):.1f}" r="4" fill="{colour}"/>')
            if lab:
                o.append(f'<text x="{X(x) + 6:.1f}" y="{Y(y) - 6:.1f}" fill="{colour}">{lab}</text>')
        o.append(f'<circle cx="{W - R + 14}" cy="{T + 10 + 18 * i}" r="4" fill="{colour}"/>')
        o.append(f'<text x="{W - R + 22}" y="{T + 14 + 18 * i}">{name}</text>')
    o.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(o) + "\n")
    return True


def rows(md, prefix):
    return [[c.strip() for c in line.strip().strip("|").split("|")]
            for line in md.splitlines() if line.startswith("| " + prefix)]


def plots(sec, root):
    """SVG plots next to BENCHMARKS.md (bench/plots/); returns Markdown image links."""
    import os
    os.makedirs(f"{root}/bench/plots", exist_ok=True)
    links = {}
    gm = rows(sec["1"], "GM sum")
    ka = rows(sec["1"], "Kasdin")
    win = [(num(r[2]), num(r[4]), r[0].replace("GM sum, ", "").replace(" (default)", "")) for r in gm]
    inner = [(num(r[2]), num(r[6]), "") for r in gm]
    kas = [(num(r[1 + 1]), 0.02, "Kasdin " + r[0].split("2^")[-1]) for r in ka]
    if svg(f"{root}/bench/plots/bias_instability.svg",
           "Bias-instability generator: cost against ADEV error",
           "ns per sample (thread CPU time)", "max |ADEV/(0.664 B) - 1| [%]",
           [("GM sum, window 0.1-1e4 s", "#1f77b4", win),
            ("GM sum, 1-1000 s", "#ff7f0e", inner),
            ("Kasdin FFT (table bound)", "#2ca02c", kas)]):
        links["1"] = "![BI generator: cost against error](bench/plots/bias_instability.svg)\n"
    sc = rows(sec["6"], "")
    pr = [(num(r[2]), num(r[12]), r[0]) for r in sc if len(r) > 12 and r[1] == "pruned"]
    if svg(f"{root}/bench/plots/scaling.svg", "Simulate + OADEV + identify at 1 kHz (pruned, generated)",
           "samples", "wall time [s]", [("total", "#d62728", pr)]):
        links["6"] = "![Scaling](bench/plots/scaling.svg)\n"
    return links


MISSES = """### Where a goal is missed: by how much, why, what would close it

* **OADEV on one thread** is 6–9× faster than allantools (CPU and wall time, §5), not 10×;
  with sagnac's default of all cores (2 here) it was 5–14× faster in wall time over four runs
  of this script on the shared machine (the second thread competes with other processes for
  the 2 cores, and the 2-thread wall time moved 0.19–0.92 s), at 6e-13 relative difference.
  The goal is therefore not reliably met. Both are memory-bound streaming passes (one pass over θ
  per τ: ≈ 1.5–2 ns per sample-τ for sagnac, ≈ 10–15 ns for numpy). What would close the
  single-thread gap: evaluate several τ per pass over cache-sized blocks of θ (each block read
  from memory once for all octaves instead of once per τ), or use the strided estimator
  (`--stride 8`: 1.5–3× faster at ≤ 4 % wider CIs).
* **24 h at 1 kHz under 10 s wall** is at the limit: the pruned run (median of 5) measured
  9.8 s wall at load average ≈ 3 (the table), but 10.3 s and 12.4 s in earlier runs at load
  3.5–5, with 9.1–9.5 s of process CPU every time (§6): ≈ 6.7 s is the single-threaded
  simulation (≈ 19 normal draws per sample, the floor of §3),
  ≈ 2–3.5 s the all-octave OADEV with CIs on 2 threads, identification is negligible. What would
  close it with margin: run the generated simulator's random units on both cores (the units
  are independent streams; folding them in the documented order keeps the samples
  bit-identical) — ≈ 2× on the simulation, i.e. ≈ 6 s in total. The generic model's
  `fill_parallel` does this but measured slower than one thread (generic2 row: 2× the CPU),
  because it re-buffers every unit per 16 k-sample chunk; filling one buffer per thread
  holding the partial sums of its units would remove most of that traffic.
* **Pruning accuracy with an ADC** (§2–3 second table): the plan's same-seed ratio
  ADEV(full − pruned)/ADEV(full) agrees with the measurement to a few 0.1 % for every scene
  without an ADC, but spec/full.yaml (0.1 mV ADC) measures 1.5–3.6 % against 0.3–0.9 %
  predicted. With the ADC removed from both models the measurement returns to the prediction,
  so the excess is LSB rounding of two slightly different signals — a difference the plan does
  not model (its budgeted quantity, the expected ADEV change, is not affected).
* **7 days at 1 kHz** (6.05e8 samples) runs: θ alone is 4.8 GB (peak RSS 4.6 GB), 70–80 s of
  CPU, 86 s wall at load ≈ 4; the record's y is never held (streamed into θ).

"""


def main():
    out, target = sys.argv[1], sys.argv[2]
    sec = {k: open(f"{out}/{k}.md").read() for k in ["1", "2", "4", "5", "6", "6b"]}
    try:
        sec["5b"] = open(f"{out}/5b.md").read()
    except FileNotFoundError:
        sec["5b"] = ""
    global LOAD6
    m = re.search(r"load average ([0-9.]+)", sec["6"])
    LOAD6 = m.group(1) if m else "?"
    goals = []
    r = cells(sec["2"], "spec/vg910q.yaml", "static_day")
    if r:
        ratio = num(r[8])
        goals.append(f"| pruned static-scene simulator of spec/vg910q.yaml within 2× of the floor "
                     f"| pruned ÷ floor = {r[8]} ({r[5]} ns vs {r[6].split('/')[-1].strip()} ns "
                     f"for {r[2].split('→')[-1]} draws) | {'met' if ratio <= 2 else 'missed'} |")
    r = cells(sec["5"], "| 1e+07")
    if r:
        ratio, wall, rel = num(r[4]), num(r[6]), num(r[8])
        verdict = ("met" if ratio >= 10 else "met with 2 threads (wall), missed on 1 thread"
                   if wall >= 10 else "missed") if rel <= 1e-9 else "missed (values differ)"
        goals.append(f"| OADEV ≥ 10× faster than allantools at ≤ 1e-9 relative, 1e7 samples "
                     f"| {r[4]} on 1 thread (CPU time), {r[6]} with 2 threads (wall, same load); "
                     f"max relative difference {r[8]} | {verdict} |")
    r = cells(sec["5b"], "1e7 f64 .npy")
    if r:
        goals.append(f"| `sagnac allan` whole process on 1e7 samples ≥ 30× allantools in-process "
                     f"(load + oadev), ≤ 1e-9 relative | {r[5]} ({r[2]} s vs {r[4]} s wall); max "
                     f"relative difference {r[6]} | {'met' if num(r[5]) >= 30 else 'missed'} |")
    r = cells(sec["5b"], "ADIS16405 CSV")
    if r:
        goals.append(f"| ADIS16405 CSV within 2× of the same data as .npy | CSV ÷ .npy = "
                     f"{1 / num(r[5]):.3g} ({r[2]} s vs {r[4]} s wall) "
                     f"| {'met' if 1 / num(r[5]) <= 2 else 'missed'} |")
    for variant in ["pruned", "batch2"]:
        r = cells(sec["6"], f"| 24h | {variant}")
        if r and len(r) > 16:
            ratio = num(r[14])
            goals.append(f"| 24 h at 1 kHz: simulate + all-octave OADEV + identify ≤ 8× the "
                         f"normal-draw floor ({variant}) | {r[12]} s wall ({r[9]} + {r[10]} + "
                         f"{r[11]} s) = {r[14]}× the floor's {r[13]} s, side by side; predicted "
                         f"ADEV change {r[6]}, measured {r[7]}; peak RSS {r[15]} MB "
                         f"| {'met' if ratio <= 8 else 'missed (see §6)'} |")
    r = cells(sec["6"], "| 24h | pruned")
    if r:
        goals.append(f"| normal draws per sample of vg910q static_day at 1 kHz ≤ 6 (default "
                     f"budget) | {r[3]} | {'met' if num(r[3]) <= 6 else 'missed'} |")
    a, b = cells(sec["6"], "| 24h | batch1"), cells(sec["6"], "| 24h | batch2")
    if a and b:
        s = num(a[9]) / num(b[9])
        goals.append(f"| simulator scaling ≥ 1.8× on 2 threads, bit-identical | simulate + θ "
                     f"{a[9]} s → {b[9]} s: {s:.2f}× (wall, shared machine) "
                     f"| {'met' if s >= 1.8 else 'missed (see §6)'} |")
    r = cells(sec["6b"], "| sagnac sim (plan)")
    if r:
        goals.append(f"| `sagnac sim` 24 h static_day to .npy ≥ 10× faster than numpy + scipy "
                     f"| {r[1]} s, numpy + scipy ÷ sagnac = {r[4]} (median of pairs) "
                     f"| {'met' if num(r[4]) >= 10 else 'missed (see §6b)'} |")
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
        f.write(MISSES)
        import os
        links = plots(sec, os.path.dirname(os.path.abspath(target)))
        for k in ["1", "2", "4", "5", "5b", "6", "6b"]:
            if not sec[k]:
                continue
            f.write(sec[k].rstrip() + "\n\n")
            if k in links:
                f.write(links[k] + "\n")
        f.write(KEPT)


if __name__ == "__main__":
    KEPT = kept(sys.argv[2])
    LOAD6 = "?"
    main()
