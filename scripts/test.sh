#!/usr/bin/env bash
# Sets up a fresh machine, builds Corridor and runs the whole test suite.
# This is the README's test command and what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# With MPI, so that the two-rank campaign test runs instead of skipping.
bash scripts/build.sh -DCORRIDOR_WITH_MPI=ON
ctest --test-dir "${CORRIDOR_BUILD_DIR:-build}" --output-on-failure -j "${CORRIDOR_JOBS:-2}" \
  --timeout 900
