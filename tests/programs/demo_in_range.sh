#!/bin/bash
# The demo's run on this build (cemented_triaxial's defaults, seed 1) inside
# the range of the committed runs of seeds 1-8 (docs/demo/ranges.csv), each
# range widened by a quarter of its width on either side: the committed runs
# were made with GCC on this project's machine, another machine's rounding
# takes the run along another path (docs/validation.md#the-demo).
#   demo_in_range.sh CEMENTED_TRIAXIAL PYTHON3 SOURCE_DIR WORKDIR
set -euo pipefail
exe=$1 python=$2 source=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
"$exe" --out "$work" >"$work/results.csv" 2>"$work/progress.txt"
"$python" "$source/tools/demo_report.py" check "$work" "$source/docs/demo/ranges.csv" --strict --widen=0.25
