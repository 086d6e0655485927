#!/usr/bin/env bash
# Set up .venv and run the test suite (includes the benchmark smoke run).
# pytest's exit code is passed through: "no tests collected" (5) fails like any non-zero.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash tools/setup.sh
export MPLBACKEND=Agg
set +e
.venv/bin/python -m pytest -q --durations=15 "$@"
rc=$?
set -e
if [ "$rc" -eq 5 ]; then echo "test.sh: pytest collected no tests: failing" >&2; exit 5; fi
exit "$rc"
