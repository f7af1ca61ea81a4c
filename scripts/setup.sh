#!/usr/bin/env bash
# Installs the Debian packages bondlaw needs, only those that are missing.
# Usage: scripts/setup.sh [extra-package ...]   (run as root on Debian 12)
set -euo pipefail
packages=(cmake make g++ clang libclang-rt-14-dev libeigen3-dev doctest-dev libbenchmark-dev  # clang-rt: sanitizers, libFuzzer
          liblammps-dev libfmt-dev libopenmpi-dev openmpi-bin                                 # the LAMMPS integration
          python3-dev pybind11-dev python3-numpy python3-pytest python3-vtk9 "$@")            # the Python module; VTK reader
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}" >/dev/null
fi
