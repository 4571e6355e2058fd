# Nightly Monte Carlo gate for GitHub Actions (copy to .github/workflows/nightly.yml).
# See docs/reports.md, "Nightly job".
#
# The last accepted baseline store is kept in the Actions cache: each run
# restores the newest one, and a run that is accepted saves its own store
# under a new key (caches are immutable), which later runs restore by prefix.
name: nightly-monte-carlo
on:
  schedule:
    - cron: "0 2 * * *"
  workflow_dispatch: {}

jobs:
  nightly:
    runs-on: ubuntu-latest
    container: debian:bookworm
    env:
      CAMPAIGN: configs/campaigns/quick.yaml
      CRITERIA: configs/criteria/smoke.yaml
      BASELINE_DIR: baselines/quick
    steps:
      - uses: actions/checkout@v4
      - name: Dependencies and build
        run: bash scripts/setup.sh && bash scripts/build.sh
      - name: Restore the accepted baseline
        uses: actions/cache/restore@v4
        with:
          path: baselines/quick
          key: corridor-baseline-quick-${{ github.run_id }}
          restore-keys: corridor-baseline-quick-
      - name: Run, check, compare, report, promote
        id: gate
        run: |
          scripts/nightly/nightly.sh --corridor build/corridor --campaign "$CAMPAIGN" \
            --criteria "$CRITERIA" --baseline-dir "$BASELINE_DIR" --out artifacts
      - name: Save the promoted baseline
        if: success()
        uses: actions/cache/save@v4
        with:
          path: baselines/quick
          key: corridor-baseline-quick-${{ github.run_id }}
      - name: Publish JUnit, HTML, PDF and logs
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: nightly-monte-carlo
          path: |
            artifacts/junit.xml
            artifacts/report/
            artifacts/compare.txt
            artifacts/compare.json
            artifacts/nightly.log
      - name: Test report
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: artifacts/junit.xml
