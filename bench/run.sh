#!/usr/bin/env bash
# Regenerates BENCHMARKS.md (issue 7: speed against error; section 7 by bench/mc.sh):
#
#     bash bench/run.sh            # everything, ~10-20 min on the 2-core machine
#     SKIP_7D=1 bash bench/run.sh  # without the 7-day scaling run (≈ 5 GB of θ, minutes)
#
# Builds `sagnac-bench` (release profile), runs its sections, compares OADEV with allantools
# in a throw-away virtual environment under /tmp (allantools is never a project dependency),
# times the scaling runs under /usr/bin/time -v for peak memory, and writes BENCHMARKS.md.
# A "## Scenes: full vs pruned" section already in BENCHMARKS.md (the planner's) is kept.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
cargo build --release -p sagnac-bench
BIN="$CARGO_TARGET_DIR/release/sagnac-bench"
OUT="$(mktemp -d /tmp/sagnac-bench.XXXXXX)"
VENV="${ALLANTOOLS_VENV:-/tmp/sagnac-allantools-venv}"

echo "bench: bias-instability generator" >&2
"$BIN" bi > "$OUT/1.md"
echo "bench: simulators per scene" >&2
"$BIN" sim > "$OUT/2.md"
echo "bench: compensator" >&2
"$BIN" comp > "$OUT/4.md"

echo "bench: OADEV against allantools" >&2
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
"$VENV/bin/pip" install -q -r bench/allantools/requirements.txt
"$VENV/bin/python" bench/allantools/compare.py "$BIN" "$OUT/5.md"
echo "bench: whole-process sagnac allan against allantools; CSV against .npy" >&2
cargo build --release -p sagnac-cli
"$VENV/bin/python" bench/allantools/whole.py "$CARGO_TARGET_DIR/release/sagnac" "$OUT/5b.md"

echo "bench: scaling" >&2
row() { # label variant reps
    local t="$OUT/time-$1-$2.txt"
    local r
    r="$(/usr/bin/time -v "$BIN" scale "$1" "$2" "$3" 2> "$t")"
    local rss cpu
    rss="$(awk -F': ' '/Maximum resident set size/ {printf "%.0f", $2/1024}' "$t")"
    cpu="$(awk -F': ' '/User time/ {u=$2} /System time/ {s=$2} END {printf "%.3g", (u+s)/'"$3"'}' "$t")"
    echo "$r $rss | $cpu |"
}
{
    echo "## 6. Scaling: simulate + all-octave OADEV + identify at 1 kHz"
    echo
    echo "Machine: $("$BIN" machine)."
    echo "Command: \`sagnac-bench scale LABEL VARIANT REPS\` under \`/usr/bin/time -v\` (bench/run.sh)."
    echo "spec/vg910q.yaml at rest, 20 °C, 1 kHz, seed 1. The simulator streams \`u\` into"
    echo "\`ThetaBuilder\` (mean of the first 65536 samples removed), so only θ (8 B/sample) is held;"
    echo "then \`analysis::allan\` (octave τ, lag-1 noise id, Greenhall EDF, 1σ χ² CIs, 2 threads)"
    echo "and \`identify\` (weighted NNLS, m ≤ N/4). *pruned*: generated simulator of the plan's"
    echo "pruned model (multi-rate sections included); *gen*: generated simulator of the spec's model;"
    echo "*batch1*/*batch2*: the runtime's batch interpreter (\`fill_parallel\`, what \`sagnac sim\` runs)"
    echo "over the same pruned model on 1 / 2 threads (bit-identical to *pruned*). Stage times are wall-clock"
    echo "medians of REPS runs in one process. *floor*: right after each run, the same number of normals"
    echo "(one per sample) drawn once in a bare loop; *÷ floor* is the median of the per-run ratios"
    echo "(side by side, so the machine's load cancels). Predicted: the plan's max expected"
    echo "|σ_P/σ_F − 1| (budget 1 %). Measured: the largest |σ̂/σ_F − 1| over octave τ whose 1σ interval"
    echo "is within ±2 %, and how many octave points miss the full model's theory by more than their 1σ"
    echo "interval (about a third is expected by chance). Peak RSS is the process maximum; process CPU"
    echo "is (user + system) / REPS from \`/usr/bin/time\`. Load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)."
    echo
    echo "| duration | variant | samples | draws/sample | τ | identified (true: Q 0.14, N 0.04, B 1, K 1.25) | predicted ADEV change | measured | runs | simulate + θ s | OADEV + CIs s | identify s | total s | floor s | ÷ floor | peak RSS MB | process CPU s |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    row 1h pruned 5
    row 24h pruned 5
    row 24h gen 1
    row 24h batch1 5
    row 24h batch2 5
    if [ -z "${SKIP_7D:-}" ]; then
        row 7d pruned 1
    elif grep -q '^| 7d |' BENCHMARKS.md 2>/dev/null; then
        # Keep the last measured 7-day row, marked as such.
        grep '^| 7d |' BENCHMARKS.md | sed 's/| 7d |/| 7d (earlier run of this script) |/'
    fi
    echo
} > "$OUT/6.md"

echo "bench: sagnac sim against numpy + scipy" >&2
NPVENV="${NUMPY_VENV:-/tmp/sagnac-numpy-venv}"
if [ ! -x "$NPVENV/bin/python" ]; then
    python3 -m venv "$NPVENV"
fi
"$NPVENV/bin/pip" install -q -r bench/numpy_sim/requirements.txt
cargo build --release -p sagnac-cli
SAGNAC="$CARGO_TARGET_DIR/release/sagnac"
wall() { # command... → wall seconds under /usr/bin/time
    /usr/bin/time -f %e "$@" 2>&1 >/dev/null | tail -n 1
}
{
    echo "## 6b. \`sagnac sim\` against a numpy + scipy script"
    echo
    echo "Machine: $("$BIN" machine). Load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)."
    echo "Whole process, wall s, 5 runs each, alternating (A B A B …), median; *ratio* is the median of"
    echo "the per-pair ratios. A: \`sagnac sim spec/vg910q.yaml --scene static_day --out /tmp/sd.npy\`"
    echo "(24 h at 100 Hz, the scene's plan, batch interpreter on all cores, 8.64e6 × 6 f64 = 415 MB)."
    echo "B: \`python bench/numpy_sim/sim.py /tmp/sd_np.npy\` (the spec's terms with numpy's generator"
    echo "and \`scipy.signal.lfilter\` for the 16 GM sections, the same six columns, \`np.save\`)."
    echo "C: A with \`--full\` (every section every sample), against B."
    echo
    echo "| command | median s | min s | max s | ratio B ÷ it (median of pairs) |"
    echo "|---|---|---|---|---|"
    python3 - "$SAGNAC" "$NPVENV/bin/python" <<'PY'
import statistics, subprocess, sys, time
sagnac, py = sys.argv[1], sys.argv[2]
cmds = {
    "sagnac sim (plan)": [sagnac, "sim", "spec/vg910q.yaml", "--scene", "static_day", "--out", "/tmp/sagnac-bench-sd.npy"],
    "sagnac sim --full": [sagnac, "sim", "spec/vg910q.yaml", "--scene", "static_day", "--full", "--out", "/tmp/sagnac-bench-sd-full.npy"],
    "numpy + scipy": [py, "bench/numpy_sim/sim.py", "/tmp/sagnac-bench-sd-np.npy"],
}
def wall(c):
    t = time.perf_counter()
    subprocess.run(c, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t
for c in cmds.values():
    wall(c)  # warm-up
times = {k: [] for k in cmds}
for _ in range(5):
    for k, c in cmds.items():
        times[k].append(wall(c))
base = times["numpy + scipy"]
for k, v in times.items():
    r = statistics.median(b / a for a, b in zip(v, base))
    print(f"| {k} | {statistics.median(v):.3g} | {min(v):.3g} | {max(v):.3g} | {r:.3g} |")
PY
    echo
} > "$OUT/6b.md"

python3 bench/assemble.py "$OUT" BENCHMARKS.md
# Section 7 (the Monte-Carlo campaign) times the sagnac binary; it appends itself.
bash bench/mc.sh >&2
# Section 8 (sagnac.allan against allantools.oadev in one Python process) likewise.
bash bench/python.sh >&2
echo "bench: wrote BENCHMARKS.md (sections in $OUT)" >&2
