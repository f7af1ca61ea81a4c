#!/usr/bin/env bash
# Sets up bondlaw for a Python user (Debian 12, as root): the packages, the
# module built for one interpreter and installed into its site-packages with
# the example programs it calls (bondlaw/programs: cemented_triaxial,
# bonded_pair; bondlaw.examples finds them there), the C++ headers and CMake
# package under /usr/local, then the README's five-line example run with
# that interpreter.
#
# The interpreter: $PYTHON if set (it must import numpy), else the python3 on
# PATH if it imports numpy (a venv, conda, pyenv with numpy), else Debian's
# /usr/bin/python3 (with python3-numpy); the one chosen is said in one line.
# Usage: [PYTHON=/path/to/python] scripts/python.sh [build-dir]   (default: build-python)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh python3-dev pybind11-dev python3-numpy python3-pytest python3-tqdm python3-matplotlib
build=${1:-build-python}
has_numpy() { "$1" -c "import numpy" >/dev/null 2>&1; }
if [ -n "${PYTHON:-}" ]; then
  python=$(command -v "$PYTHON") || { echo "python.sh: PYTHON=$PYTHON is not a program" >&2; exit 1; }
  has_numpy "$python" || { echo "python.sh: $python cannot import numpy: install numpy for it, or leave PYTHON unset" >&2; exit 1; }
  why="PYTHON"
elif path_python=$(command -v python3) && has_numpy "$path_python"; then
  python=$path_python
  why="the python3 on PATH"
else
  python=/usr/bin/python3
  why="Debian's: the python3 on PATH, ${path_python:-none}, cannot import numpy; PYTHON=... picks another"
fi
python=$("$python" -c "import sys; print(sys.executable)")
site=$("$python" -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")
echo "python.sh: building for $python ($why), installing into $site"
mkdir -p "$build" && echo "$python" >"$build/python_interpreter"  # for scripts that run the package next
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DBONDLAW_LIBRARY_ONLY=ON -DBONDLAW_BUILD_PYTHON=ON \
      -DBONDLAW_BUILD_EXAMPLES=ON -DPython_EXECUTABLE="$python" -DBONDLAW_PYTHON_INSTALL_DIR="$site" >/dev/null
cmake --build "$build" -j"$(nproc)" --target bondlaw_python_core cemented_triaxial bonded_pair
cmake --install "$build" >/dev/null
echo "python.sh: also installed the C++ headers and the CMake package under $(cmake -L -N "$build" | \
  sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p')"
cd /tmp  # not the source tree: the installed package is the one imported
"$python" - <<'PY'
import bondlaw
law = bondlaw.ContactLaw()                                   # the paper's basic set
bond = law.make_bond(1e-4, 1e-4, 0.29 * 2e-4, 0.0)           # R1, R2, Db, Hb [m]: a parallel bond
k = bondlaw.contact_kinematics([0, 0, 0], [0, 0, 0], [0, 0, 0], 1e-4, [0, 0, 2.000001e-4], [0, 0, 0], [0, 0, 0], 1e-4, 1e-8)
print(law.step(law.form_bond(bondlaw.State(), bond, 0.0), bond, k).loads.force)  # [0 0 -3.0e-06] N: pulled back
import bondlaw.examples
bondlaw.examples.program("cemented_triaxial")  # the drivers' programs, found without BONDLAW_EXAMPLES_DIR
PY
echo "python.sh: bondlaw is ready for $python (run your scripts with it)"
