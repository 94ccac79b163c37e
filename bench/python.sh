#!/usr/bin/env bash
# The Python benchmark (issue 14): sagnac.allan against allantools.oadev on 1e7 samples in
# one Python process; rewrites (or appends) BENCHMARKS.md's section 8.
#
#     bash bench/python.sh                         # pip install ./python (release) into a /tmp venv
#     SAGNAC_PYTHONPATH=DIR bash bench/python.sh   # an already built package dir instead
#                                                  # (e.g. target/python-stage of tests/python.rs)
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${PYTHON_BENCH_VENV:-/tmp/sagnac-python-bench-venv}"
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
"$VENV/bin/pip" install -q -r bench/allantools/requirements.txt
if [ -z "${SAGNAC_PYTHONPATH:-}" ]; then
    "$VENV/bin/pip" install -q ./python
fi
OUT="$(mktemp -d /tmp/sagnac-python-bench.XXXXXX)"
PYTHONPATH="${SAGNAC_PYTHONPATH:-}" "$VENV/bin/python" bench/python_allan.py "$OUT/8.md" "${N:-1e7}"
python3 - "$OUT/8.md" BENCHMARKS.md <<'PY'
import re, sys
section, target = open(sys.argv[1]).read(), sys.argv[2]
text = open(target).read()
m = re.search(r"^## 8\. .*?(?=^## |\Z)", text, re.M | re.S)
text = text[:m.start()] + section + text[m.end():] if m else text.rstrip() + "\n\n" + section
open(target, "w").write(text)
PY
echo "bench: wrote BENCHMARKS.md section 8 ($OUT)" >&2
