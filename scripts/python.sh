#!/usr/bin/env bash
# Sets up bondlaw for a Python user (Debian 12, as root): the packages, the
# module built and installed into Debian's python3
# (/usr/local/lib/python3.X/dist-packages/bondlaw), then the README's
# five-line example run with that python3.
# Usage: scripts/python.sh [build-dir]   (default: build-python)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh python3-dev pybind11-dev python3-numpy python3-pytest python3-tqdm python3-matplotlib
build=${1:-build-python}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DBONDLAW_LIBRARY_ONLY=ON -DBONDLAW_BUILD_PYTHON=ON \
      -DPython_EXECUTABLE=/usr/bin/python3 >/dev/null
cmake --build "$build" -j"$(nproc)"
cmake --install "$build" >/dev/null
cd /tmp  # not the source tree: the installed package is the one imported
/usr/bin/python3 - <<'PY'
import bondlaw
law = bondlaw.ContactLaw()                                   # the paper's basic set
bond = law.make_bond(1e-4, 1e-4, 0.29 * 2e-4, 0.0)           # R1, R2, Db, Hb [m]: a parallel bond
k = bondlaw.contact_kinematics([0, 0, 0], [0, 0, 0], [0, 0, 0], 1e-4, [0, 0, 2.000001e-4], [0, 0, 0], [0, 0, 0], 1e-4, 1e-8)
print(law.step(law.form_bond(bondlaw.State(), bond, 0.0), bond, k).loads.force)  # [0 0 -3.0e-06] N: pulled back
print("bondlaw installed in", bondlaw.__file__.rsplit("/", 1)[0])
PY
