#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite: gcc and clang with warnings
# as errors (with gcc also the LAMMPS bond style built for the default
# target, and its pair decks), then once more under AddressSanitizer + UndefinedBehaviorSanitizer
# (there without the slow cemented-sand test; the all-feature-set tests run
# with gcc only).
# Usage: scripts/test.sh [build-root]   (default: build-test)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
root=${1:-build-test}
jobs=$(nproc)

run() {  # name, ctest arguments (quoted), then extra cmake arguments
  local name=$1 ctest_args=$2; shift 2
  echo "=== $name ==="
  cmake -S . -B "$root/$name" -DBONDLAW_WARNINGS_AS_ERRORS=ON -DBONDLAW_BUILD_EXAMPLES=ON "$@" >/dev/null
  cmake --build "$root/$name" -j"$jobs"
  # shellcheck disable=SC2086
  ctest --test-dir "$root/$name" --output-on-failure -j"$jobs" $ctest_args
}

run gcc "" -DCMAKE_CXX_COMPILER=g++ -DCMAKE_BUILD_TYPE=Release -DBONDLAW_BUILD_BENCHMARKS=ON
# The bond style as a user's LAMMPS build compiles it (the compiler's default
# target: the batch and bond loop cloned for x86-64-v4, v3, AVX2 and the
# baseline, which GCC warns about differently), then the decks that compare
# its loads with the reference integrator's.
dir="$root/gcc-default-target"
echo "=== gcc, bond style for the default target ==="
cmake -S . -B "$dir" -DBONDLAW_WARNINGS_AS_ERRORS=ON -DBONDLAW_BUILD_EXAMPLES=ON -DCMAKE_CXX_COMPILER=g++ \
      -DCMAKE_BUILD_TYPE=Release -DBONDLAW_BUILD_BENCHMARKS=OFF -DBONDLAW_LAMMPS_ARCH= >/dev/null
if cmake --build "$dir" --target help | grep lmp_bondlaw >/dev/null; then  # (not -q: pipefail)
  cmake --build "$dir" -j"$jobs" --target lmp_bondlaw bonded_pair
  ctest --test-dir "$dir" --output-on-failure -j"$jobs" -R "^lammps_(unbonded_pair|bonded_pair|outputs)$"
fi
# The 104-feature-set tests once, with gcc (their compilation is the suite's
# largest); clang runs the named sets of test_batch.
run clang "" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release -DBONDLAW_BUILD_BENCHMARKS=ON \
    -DBONDLAW_TEST_ALL_FEATURE_SETS=OFF
# Left out under the sanitizers: the slow cemented-sand test (label "slow",
# ~10 minutes there) and the batched-against-scalar tests of all 104 feature
# sets (~40 minutes of compilation there; gcc above runs them, the named
# sets of test_batch run here).
run sanitizers "-LE slow" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBONDLAW_SANITIZE=ON \
    -DBONDLAW_BUILD_BENCHMARKS=OFF -DBONDLAW_TEST_ALL_FEATURE_SETS=OFF
# The Python setup as a user runs it (scripts/python.sh: the interpreter it
# picks, the package and its programs installed), then a driver called from
# outside the source tree with that interpreter.
echo "=== the Python setup and a driver, as a user runs them ==="
bash scripts/python.sh "$root/python-setup"
python=$(cat "$root/python-setup/python_interpreter")
(cd /tmp && "$python" -c "
import bondlaw.examples as e
r = e.triaxial(spheres=20, contents=[0, 1], shear_steps=20, progress=False)
assert set(r) == {'log', 0.0, 1.0}, set(r)
print('driver ran with', e.program('cemented_triaxial'))")
echo "all test configurations passed"
