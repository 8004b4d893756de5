#!/usr/bin/env bash
# Installs the Debian packages stickslip builds against and runs with (OpenMPI, LAMMPS), if any are missing.
# Idempotent: does nothing (and needs no network) when all are present.
set -euo pipefail
packages=(cmake g++ make git clang-format  # clang-format: the format check of scripts/test.sh
          libsundials-dev libgsl-dev libbenchmark-dev libgtest-dev
          libcli11-dev nlohmann-json3-dev libfmt-dev libomp-dev python3-matplotlib
          libopenmpi-dev openmpi-bin
          python3-dev python3-pybind11 pybind11-dev python3-numpy python3-pytest  # the Python module (docs/python.md)
          lammps)  # LAMMPS: the engine for beds beyond one machine (README "Engines: which one when")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "stickslip setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "stickslip setup: all packages present" >&2
fi
