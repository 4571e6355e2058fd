#!/usr/bin/env bash
# Sets up a fresh machine, builds Corridor and runs the shipped default job:
# the benchmark mission flown open loop at a constant 30 deg bank, written to
# out/demo-trajectory.h5 and summarized on the terminal.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
mkdir -p out
./build/corridor simulate configs/missions/rlv-entry.yaml --guidance open-loop --bank-deg 30 \
  --out out/demo-trajectory.h5
