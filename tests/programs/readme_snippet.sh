#!/bin/bash
# The README's C++ snippet compiles as it stands (warnings as errors) and
# prints what its comments say: the pulled parallel bond's force on sphere 2.
#   readme_snippet.sh CXX SOURCE_DIR WORKDIR
set -euo pipefail
cxx=$1 source=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
sed -n '/^```cpp$/,/^```$/p' "$source/README.md" | sed '1d;$d' >"$work/snippet.cpp"
[ -s "$work/snippet.cpp" ] || { echo "FAIL: README.md has no \`\`\`cpp block"; exit 1; }
"$cxx" -std=c++20 -Wall -Wextra -Wpedantic -Werror -I"$source/include" "$work/snippet.cpp" -o "$work/snippet"
out=$("$work/snippet")
echo "$out"
grep -q "^force on sphere 2: -3e-06 N, bond strength Rnt 0.0185 N$" <<<"$out" || { echo "FAIL: unexpected output"; exit 1; }
