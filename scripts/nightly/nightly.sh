#!/usr/bin/env bash
# The nightly Monte Carlo gate a team can copy (docs/reports.md, "Nightly job").
#
#   scripts/nightly/nightly.sh --campaign configs/campaigns/quick.yaml \
#       --criteria configs/criteria/smoke.yaml --baseline-dir baselines/quick \
#       --out artifacts [--corridor build/corridor] [--trials N] [--threads N] [--alpha A]
#
# Steps, each recorded in OUT/nightly.log:
#   1. corridor run CAMPAIGN --stop-when-decided CRITERIA   -> OUT/campaign.h5
#      (stops as soon as the criteria's probabilities are decided)
#   2. corridor check OUT/campaign.h5 --criteria CRITERIA --junit OUT/junit.xml
#   3. corridor compare BASELINE-DIR/campaign.h5 OUT/campaign.h5 --same-campaign
#      -> OUT/compare.json, OUT/compare.txt (skipped when there is no baseline yet)
#   4. corridor report OUT/campaign.h5 --out OUT/report [--pdf when Chromium is there]
#   5. accepted (check passed and compare found no regression): the store is
#      promoted to BASELINE-DIR/campaign.h5 (copied beside it, then renamed, so
#      a baseline is never half-written), with BASELINE-DIR/accepted.txt saying
#      when and from what.
#
# Exit status: 0 accepted, 1 rejected (a criterion failed or a regression),
# 2 bad input (a flag, a file, a store), 3 a run-time failure of a step.
set -euo pipefail

usage() {
  sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

corridor=${CORRIDOR:-corridor}
campaign= criteria= baseline_dir= out= trials= threads= alpha=0.05
while [[ $# -gt 0 ]]; do
  case "$1" in
    --campaign) campaign=${2:?}; shift 2 ;;
    --criteria) criteria=${2:?}; shift 2 ;;
    --baseline-dir) baseline_dir=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --corridor) corridor=${2:?}; shift 2 ;;
    --trials) trials=${2:?}; shift 2 ;;
    --threads) threads=${2:?}; shift 2 ;;
    --alpha) alpha=${2:?}; shift 2 ;;
    -h|--help) usage ;;
    *) echo "nightly.sh: unknown argument '$1'" >&2; usage ;;
  esac
done
for pair in "campaign:$campaign" "criteria:$criteria" "baseline-dir:$baseline_dir" "out:$out"; do
  if [[ -z ${pair#*:} ]]; then
    echo "nightly.sh: --${pair%%:*} is required" >&2
    exit 2
  fi
done
for file in "$campaign" "$criteria"; do
  if [[ ! -f $file ]]; then
    echo "nightly.sh: '$file' is not a file" >&2
    exit 2
  fi
done
if [[ -e $out/campaign.h5 ]]; then
  echo "nightly.sh: '$out/campaign.h5' exists; give a fresh --out directory" >&2
  exit 2
fi
mkdir -p "$out" "$baseline_dir"
log=$out/nightly.log
: >"$log"

step() {  # step NAME COMMAND...: runs and logs a step, returns its exit status
  local name=$1
  shift
  echo "== $name: $*" | tee -a "$log"
  set +e
  "$@" >>"$log" 2>&1
  local rc=$?
  set -e
  echo "== $name: exit $rc" | tee -a "$log"
  return $rc
}

run_args=(run "$campaign" --out "$out/campaign.h5" --stop-when-decided "$criteria" --quiet)
[[ -n $trials ]] && run_args+=(--trials "$trials")
[[ -n $threads ]] && run_args+=(--threads "$threads")
rc=0
step run "$corridor" "${run_args[@]}" || rc=$?
if [[ $rc -ne 0 ]]; then
  echo "nightly.sh: the campaign did not run (exit $rc); see $log" >&2
  exit $(( rc == 2 ? 2 : 3 ))
fi

check_rc=0
step check "$corridor" check "$out/campaign.h5" --criteria "$criteria" --junit "$out/junit.xml" ||
  check_rc=$?
[[ $check_rc -le 1 ]] || exit $(( check_rc == 2 ? 2 : 3 ))

compare_rc=0
if [[ -f $baseline_dir/campaign.h5 ]]; then
  set +e
  "$corridor" compare "$baseline_dir/campaign.h5" "$out/campaign.h5" --same-campaign \
    --alpha "$alpha" --json >"$out/compare.json" 2>>"$log"
  compare_rc=$?
  "$corridor" compare "$baseline_dir/campaign.h5" "$out/campaign.h5" --alpha "$alpha" \
    >"$out/compare.txt" 2>>"$log"
  set -e
  echo "== compare with $baseline_dir/campaign.h5: exit $compare_rc" | tee -a "$log"
  [[ $compare_rc -le 1 ]] || exit $(( compare_rc == 2 ? 2 : 3 ))
else
  echo "== compare: no baseline in $baseline_dir yet" | tee -a "$log"
fi

report_args=(report "$out/campaign.h5" --out "$out/report")
if command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1 ||
  [[ -n ${CORRIDOR_CHROMIUM:-} ]]; then
  report_args+=(--pdf)
fi
step report "$corridor" "${report_args[@]}" || exit 3

if [[ $check_rc -eq 0 && $compare_rc -eq 0 ]]; then
  cp "$out/campaign.h5" "$baseline_dir/.campaign.h5.promoting"
  mv -f "$baseline_dir/.campaign.h5.promoting" "$baseline_dir/campaign.h5"
  {
    echo "accepted $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "campaign $campaign"
    echo "criteria $criteria"
    echo "store    $(cd "$out" && pwd)/campaign.h5"
  } >"$baseline_dir/accepted.txt"
  echo "nightly.sh: ACCEPTED; $baseline_dir/campaign.h5 is the new baseline" | tee -a "$log"
  exit 0
fi
echo "nightly.sh: REJECTED (check exit $check_rc, compare exit $compare_rc); baseline kept" |
  tee -a "$log"
exit 1
