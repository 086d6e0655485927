#!/usr/bin/env bash
# Set up .venv and run the headline rigid-vs-flexible comparison on the default case.
# Usage: bash tools/main.sh [OUT_DIR]   (default out/main)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash tools/setup.sh
OUT=${1:-out/main}
CASE=${FLEXLAND_MAIN_CASE:-rlv_all_legs}
exec .venv/bin/flexland compare "$CASE" --out "$OUT"
