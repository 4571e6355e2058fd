# Nightly Monte Carlo gate for GitLab CI (copy into .gitlab-ci.yml, or include it).
# Runs on a schedule (CI/CD > Schedules); see docs/reports.md, "Nightly job".
#
# The accepted baseline store lives in a cache keyed per campaign, so every
# nightly run compares with the last accepted one and promotes its own store
# on acceptance. Use a protected runner-side directory instead of the cache
# (BASELINE_DIR) when baselines must survive cache clears.
variables:
  CAMPAIGN: configs/campaigns/quick.yaml
  CRITERIA: configs/criteria/smoke.yaml
  BASELINE_DIR: baselines/quick

nightly-monte-carlo:
  image: debian:bookworm
  rules:
    - if: $CI_PIPELINE_SOURCE == "schedule"
  before_script:
    - bash scripts/setup.sh
    - bash scripts/build.sh
  cache:
    key: corridor-baseline-quick
    paths:
      - baselines/quick/
  script:
    - scripts/nightly/nightly.sh --corridor build/corridor --campaign "$CAMPAIGN"
        --criteria "$CRITERIA" --baseline-dir "$BASELINE_DIR" --out artifacts
  artifacts:
    when: always
    expire_in: 30 days
    reports:
      junit: artifacts/junit.xml
    paths:
      - artifacts/report/
      - artifacts/compare.txt
      - artifacts/compare.json
      - artifacts/nightly.log
      - artifacts/campaign.h5
