#!/usr/bin/env bash
# Regenerates the screenshots in docs/img/ (docs/reports.md, "Screenshots"):
# runs the quick open-loop campaign with every trajectory kept, writes its
# report and photographs the main plots with headless Chromium.
#
#   scripts/reports/screenshots.sh [build/corridor]
set -euo pipefail
cd "$(dirname "$0")/../.."
corridor=${1:-build/corridor}
work=$(mktemp -d "${TMPDIR:-/tmp}/corridor-screenshots-XXXXXX")
trap 'rm -rf "$work"' EXIT
sed -e "s|^mission: .*|mission: $PWD/configs/missions/rlv-entry.yaml|" \
    -e "s|^retention: .*|retention: all|" -e "s|^trials: .*|trials: 200|" \
    configs/campaigns/quick.yaml >"$work/quick.yaml"
"$corridor" run "$work/quick.yaml" --out "$work/quick.h5" --quiet
"$corridor" report "$work/quick.h5" --out "$work/report" >/dev/null
/usr/bin/python3 scripts/reports/screenshots.py "$work/report/report.html" docs/img
