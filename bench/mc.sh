#!/usr/bin/env bash
# The Monte-Carlo campaign benchmark (issue 13), timed side by side in one run:
#
#     bash bench/mc.sh            # ≈ 2 × the campaign's time; rewrites BENCHMARKS.md's section 7
#
# spec/vg910q.yaml `static_day` shortened to 1 h at 100 Hz. One run's time is the per-run
# wall time of 10 runs on one thread (RAYON_NUM_THREADS=1, so startup and spec checking are
# amortised); the campaign is 100 units × 10 runs on all cores, files written. The goal: the
# campaign within 1.25 × (1000 × one run) ÷ cores. bench/run.sh calls this last.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
# SAGNAC_BIN: an already built binary (e.g. the test profile's, also opt-level 3).
if [ -z "${SAGNAC_BIN:-}" ]; then
    cargo build --release -p sagnac-cli
fi
BIN="${SAGNAC_BIN:-$CARGO_TARGET_DIR/release/sagnac}"
LABEL="${SAGNAC_BIN:+the binary SAGNAC_BIN names}"
LABEL="${LABEL:-release build}"
OUT="$(mktemp -d /tmp/sagnac-mc-bench.XXXXXX)"
CORES="$(nproc)"
COMMON=(mc spec/vg910q.yaml --scene static_day --duration 1h --at 60s,10min,1h)

timed() { # "wall cpu" seconds of the command (cpu = user + system, all threads)
    /usr/bin/time -f "%e %U %S" -o "$OUT/time.txt" "$@" > /dev/null
    awk '{printf "%s %.3f", $1, $2 + $3}' "$OUT/time.txt"
}
load() { cut -d' ' -f1 /proc/loadavg; }

l0="$(load)"
one10="$(RAYON_NUM_THREADS=1 timed "$BIN" "${COMMON[@]}" --units 10 --runs-per-unit 1 --out "$OUT/one")"
l1="$(load)"
camp="$(timed "$BIN" "${COMMON[@]}" --units 100 --runs-per-unit 10 --out "$OUT/campaign")"
l2="$(load)"
row="$(python3 - $one10 $camp "$CORES" <<'PY'
import sys
ow, oc, cw, cc, cores = map(float, sys.argv[1:6])
ow, oc = ow / 10, oc / 10
ideal = 1000 * ow / cores
r = cw / ideal
rc = cc / (1000 * oc)
print(f"| {ow:.3f} | {oc:.3f} | {ideal:.1f} | {cw:.1f} | {cc:.1f} | {r:.2f} | {rc:.2f} | {'met' if r <= 1.25 else 'missed'} |")
PY
)"
SECTION="$OUT/7.md"
{
    echo "## 7. Monte-Carlo campaign: 1,000 runs against one run"
    echo
    echo "Machine: $CORES cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | xargs)); load average $l0 / $l1 / $l2 before / between / after."
    echo "Command: \`bash bench/mc.sh\`: \`sagnac ${COMMON[*]}\` ($LABEL), one run = the time of"
    echo "\`--units 10 --runs-per-unit 1\` with \`RAYON_NUM_THREADS=1\` ÷ 10, campaign = \`--units 100"
    echo "--runs-per-unit 10\` on all cores (simulate, compensate, θ at 3 times, OADEV at 1 s and 100 s, all"
    echo "four files written). Goal: campaign ≤ 1.25 × (1000 × one run) ÷ cores."
    echo
    echo "Wall time is what the goal states; on the shared machine it mostly measures the other"
    echo "processes, so the CPU columns (user + system of the process, all threads) give the"
    echo "load-independent cost: campaign CPU ÷ (1000 × one run's CPU) is the machinery's overhead."
    echo
    echo "| one run wall s | one run CPU s | 1000 × one run wall ÷ cores s | campaign wall s | campaign CPU s | wall ratio (goal ≤ 1.25) | CPU ratio | goal |"
    echo "|---|---|---|---|---|---|---|---|"
    echo "$row"
    echo
} > "$SECTION"
python3 - "$SECTION" BENCHMARKS.md <<'PY'
import re, sys
sec = open(sys.argv[1]).read()
path = sys.argv[2]
text = open(path).read()
head = "## 7. Monte-Carlo campaign"
i = text.find(head)
if i >= 0:
    rest = text[i + len(head):]
    m = re.search(r"^## ", rest, re.M)
    text = text[:i] + (rest[m.start():] if m else "")
open(path, "w").write(text.rstrip() + "\n\n" + sec)
PY
cat "$SECTION"
