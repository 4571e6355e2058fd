#!/usr/bin/env bash
# Configures and builds Corridor in build/ (Release, warnings as errors).
# Extra arguments are passed to the CMake configure step, for example
#   scripts/build.sh -DCORRIDOR_SANITIZE=ON
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${CORRIDOR_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=${CORRIDOR_BUILD_TYPE:-Release} "$@"
cmake --build "$build_dir" -j "${CORRIDOR_JOBS:-2}"
