#!/usr/bin/env bash
# Installs every build and test dependency of Corridor from Debian packages.
# Idempotent: safe to run on a machine that already has them. Needs root
# (or sudo) because it calls apt-get.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang-format
  libeigen3-dev libsuitesparse-dev libsundials-dev libtbb-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev libopenmpi-dev openmpi-bin
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev libboost-math-dev
  # reports: gnuplot draws the report plots as SVG; chromium renders the HTML in its test
  gnuplot-nox chromium
  # scripts/reports/*.py (reference data, the optional h5py cross-check of report numbers)
  python3-numpy python3-scipy python3-h5py
)

if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi

export DEBIAN_FRONTEND=noninteractive
echo "corridor setup: apt-get update" >&2
$SUDO apt-get update -qq
echo "corridor setup: installing ${#packages[@]} packages" >&2
$SUDO apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
echo "corridor setup: dependencies installed" >&2
