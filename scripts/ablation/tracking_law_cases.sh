#!/usr/bin/env bash
# The single-trial part of docs/ablation.md's tracking-law rows (issue 20):
# offline tracking of Table 6.1 cases 1 and 2 (`corridor simulate`) with
# Corridor's tracking law, the printed law (its weights and rescaled bank
# weights) and the guidance seed mode. One Markdown table on stdout.
#
#   scripts/ablation/tracking_law_cases.sh [CORRIDOR]
set -euo pipefail
corridor=${1:-build/corridor}
root=$(cd "$(dirname "$0")/../.." && pwd)
mission=$root/configs/missions/rlv-entry.yaml
# The mission files live beside the benchmark's, so that its relative paths
# hold, and are removed on exit.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp" "$root"/configs/missions/.tracking-law-*.yaml' EXIT
# One table row from the JSON flight summary on stdin.
cat > "$tmp/row.py" <<'PY'
import json
import sys

d = json.load(sys.stdin)
m = d["margins"]
e = d["terminal_errors"]["altitude_m"]
print(f"| {sys.argv[1]} | {sys.argv[2]} | {d['miss_distance_m'] / 1e3:.2f} km | {e:+.0f} m "
      f"| {m['heat_rate']:+.3f} / {m['dynamic_pressure']:+.3f} / {m['normal_load']:+.3f} "
      f"| {d['solver']['failures']} |")
PY

# name and the guidance keys it adds (one per line); "default" adds none.
variants=(
  "default|"
  "tracking_law: printed (P 50, Q 1, R 1)|tracking_law: printed"
  "printed, R 0.01|tracking_law: printed
control_weight: 0.01"
  "printed, R 1e-4|tracking_law: printed
control_weight: 0.0001"
  "printed, P 500, R 0.01 (Corridor's weights)|tracking_law: printed
terminal_weight: 500
control_weight: 0.01"
  "method: seed|method: seed"
  "method: seed, R 1e-4|method: seed
control_weight: 0.0001"
)
echo "| variant | case | miss | altitude error | margins heat rate / q / n | fallbacks |"
echo "|---|---|---|---|---|---|"
i=0
for v in "${variants[@]}"; do
  name=${v%%|*}
  keys=${v#*|}
  i=$((i + 1))
  file=$root/configs/missions/.tracking-law-$i.yaml
  cp "$mission" "$file"
  { echo "guidance:"; echo "  mode: offline"; [[ -n $keys ]] && printf '%s\n' "$keys" | sed 's/^/  /'; } >> "$file"
  for c in case1 case2; do
    "$corridor" simulate "$file" --guidance offline --dispersion "$c" --json 2>/dev/null |
      /usr/bin/python3 "$tmp/row.py" "$name" "$c"
  done
done
