#!/usr/bin/env bash
# Configures and builds Corridor in build/ (Release, warnings as errors).
# Extra arguments are passed to the CMake configure step, for example
#   scripts/build.sh -DCORRIDOR_SANITIZE=ON
# Where ccache is installed it is used as the compiler launcher, with the
# repository's parent as its base directory so that clones share the cache.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${CORRIDOR_BUILD_DIR:-build}
launcher=()
if command -v ccache >/dev/null 2>&1; then
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(cd .. && pwd)}
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=${CORRIDOR_BUILD_TYPE:-Release} \
  "${launcher[@]}" "$@"
cmake --build "$build_dir" -j "${CORRIDOR_JOBS:-2}"
