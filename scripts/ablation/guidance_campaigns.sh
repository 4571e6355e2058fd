#!/usr/bin/env bash
# The campaign part of docs/ablation.md ("Guidance and campaigns"): one
# shipped Table 6.1 campaign (200 trials, its seed) flown with the default
# guidance and with each guidance addition switched off in turn, then one
# table of figures (scripts/ablation/campaign_figures.py).
#
#   scripts/ablation/guidance_campaigns.sh offline|online OUTDIR [CORRIDOR] [VARIANTS]
#
# VARIANTS is a comma-separated list of variant names (below) to fly and
# tabulate, in that order; without it every variant of the mode is flown.
# The runs are sequential (2 threads each); an existing store is resumed, so
# an interrupted sweep can be restarted with the same command.
set -euo pipefail
mode=${1:?offline or online}
out=${2:?output directory}
corridor=${3:-build/corridor}
selected=${4:-}
root=$(cd "$(dirname "$0")/../.." && pwd)
campaign=$root/configs/campaigns/table6-1-$mode.yaml
mission=$root/configs/missions/rlv-entry.yaml
mkdir -p "$out"

# name and the guidance keys it adds (one per line); "default" adds none.
variants=(
  "default|"
  "no-path-margins|path_margin: {heat_rate: 0, dynamic_pressure: 0, normal_load: 0}"
  "no-bank-sign|keep_reference_bank_sign: false"
  "seed-weights|terminal_weight: 50
bank_state_weight: 1"
  "bank-error-20|bank_error_max_deg: 20"
  "seed-law|tracking_law: printed"
  "seed-law-corridor-weights|tracking_law: printed
terminal_weight: 500
control_weight: 0.01"
  "seed|method: seed"
)
if [[ $mode == offline ]]; then
  variants+=("linearize-about-plan|linearize_about_plan: true")
else
  variants+=("no-elastic-retry|reference_elastic_weight: 0" "no-replan|recovery_iterations: 0")
fi

if [[ -n $selected ]]; then
  chosen=()
  IFS=, read -r -a names <<< "$selected"
  for n in "${names[@]}"; do
    found=
    for v in "${variants[@]}"; do
      [[ ${v%%|*} == "$n" ]] && { chosen+=("$v"); found=1; }
    done
    [[ -n $found ]] || { echo "guidance_campaigns.sh: unknown $mode variant '$n'" >&2; exit 2; }
  done
  variants=("${chosen[@]}")
fi

columns=()
for v in "${variants[@]}"; do
  name=${v%%|*}
  keys=${v#*|}
  file=$out/$mode-$name.yaml
  # The shipped campaign with an absolute mission path and the added keys
  # appended to its guidance block.
  awk -v mission="$mission" -v keys="$keys" '
    /^mission:/ { print "mission: " mission; next }
    { print }
    /^guidance:/ && keys != "" { n = split(keys, k, "\n"); for (i = 1; i <= n; ++i) print "  " k[i] }
  ' "$campaign" > "$file"
  store=$out/$mode-$name.h5
  resume=()
  [[ -e $store ]] && resume=(--resume)
  "$corridor" run "$file" --trials 200 --threads 2 --out "$store" "${resume[@]}" \
    > "$out/$mode-$name.log" 2>&1 || true
  columns+=("$name=$store")
done
/usr/bin/python3 "$root/scripts/ablation/campaign_figures.py" "${columns[@]}"
