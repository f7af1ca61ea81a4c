#!/bin/bash
# docs/reference.md is what tools/reference.py makes of the headers and the
# reference examples now (a field, comment or declaration changed without
# regenerating it fails here).
#   reference_current.sh SOURCE_DIR WORKDIR
set -euo pipefail
source=$1 work=$2
mkdir -p "$work"
python3 "$source/tools/reference.py" --output "$work/reference.md"
if ! diff -u "$source/docs/reference.md" "$work/reference.md"; then
  echo "FAIL: docs/reference.md is not current: run python3 tools/reference.py and commit docs/reference.md"
  exit 1
fi
