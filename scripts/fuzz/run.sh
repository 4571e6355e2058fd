#!/usr/bin/env bash
# Builds and runs the readers' fuzzer (scripts/fuzz/readers_fuzz.cc) on the
# committed corpus. Outside the default test suite. Usage:
#   scripts/fuzz/run.sh [INPUTS [SEED]]      (default 100000 inputs, seed 1)
# Exit 0 when no input crashed, hung, exhausted memory or escaped the
# readers' InputError; findings are saved under fuzz-findings/.
set -euo pipefail
cd "$(dirname "$0")/../.."
build_dir=${CORRIDOR_BUILD_DIR:-build}
inputs=${1:-100000}
seed=${2:-1}
if [ ! -f "$build_dir/build.ninja" ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCORRIDOR_FUZZ=ON
else
  cmake -S . -B "$build_dir" -DCORRIDOR_FUZZ=ON > /dev/null
fi
cmake --build "$build_dir" -j "${CORRIDOR_JOBS:-2}" --target corridor_fuzz_readers
exec "$build_dir/scripts/fuzz/corridor_fuzz_readers" --corpus scripts/fuzz/corpus \
  --findings fuzz-findings --inputs "$inputs" --seed "$seed"
