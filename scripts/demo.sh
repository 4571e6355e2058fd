#!/usr/bin/env bash
# Sets up a fresh machine, builds Corridor and runs the shipped default job:
# the demo campaign (24 Table 6.1 dispersed trials under offline
# reference-tracking guidance) into out/demo.h5, then its report into
# out/demo-report/ (report.html, report.json, trials.csv), and prints the
# report's summary.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
mkdir -p out
./build/corridor run configs/campaigns/demo.yaml --out out/demo.h5
./build/corridor report out/demo.h5 --out out/demo-report
echo "Open out/demo-report/report.html in a browser for the plots."
