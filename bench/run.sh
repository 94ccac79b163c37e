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
    echo "pruned model; *gen*: generated simulator of the spec's model; *generic2*: runtime model"
    echo "of the pruned plan with \`fill_parallel\` on 2 threads. Stage times are wall-clock medians of"
    echo "REPS runs in one process; peak RSS is that process's maximum; process CPU is"
    echo "(user + system) / REPS from \`/usr/bin/time\` — on the shared machine it is the load-independent"
    echo "figure (the sum over both threads where two are used)."
    echo
    echo "| duration | variant | samples | draws/sample | τ | identified (true: Q 0.14, N 0.04, B 1, K 1.25) | runs | simulate + θ s | OADEV + CIs s | identify s | total s | peak RSS MB | process CPU s |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    row 1h pruned 5
    row 24h pruned 5
    row 24h gen 1
    row 24h generic2 1
    if [ -z "${SKIP_7D:-}" ]; then
        row 7d pruned 1
    elif grep -q '^| 7d |' BENCHMARKS.md 2>/dev/null; then
        # Keep the last measured 7-day row, marked as such.
        grep '^| 7d |' BENCHMARKS.md | sed 's/| 7d |/| 7d (earlier run of this script) |/'
    fi
    echo
} > "$OUT/6.md"

python3 bench/assemble.py "$OUT" BENCHMARKS.md
# Section 7 (the Monte-Carlo campaign) times the sagnac binary; it appends itself.
bash bench/mc.sh >&2
# Section 8 (sagnac.allan against allantools.oadev in one Python process) likewise.
bash bench/python.sh >&2
echo "bench: wrote BENCHMARKS.md (sections in $OUT)" >&2
