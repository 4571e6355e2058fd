# The gate a nightly job runs on the shipped campaigns:
#
#   corridor check runs/nightly.h5 --criteria configs/criteria/nightly.yaml --junit check.xml
#
# Exit 0 when every criterion holds, 1 when one does not, 2 for a bad store or
# a bad criteria file. Each criterion becomes one JUnit test case carrying its
# measured value and bound.
#
# Probability criteria compare the ONE-SIDED Clopper-Pearson lower bound, at
# `confidence`, on P(constraint held) with probability_at_least. A trial
# holds a constraint when it did not fail (status 0) and its margin
# (1 - peak / limit) is >= 0. With zero violations, demonstrating 0.9973 at
# 95 % confidence takes at least 1109 trials; a smaller campaign cannot pass
# these gates however good the guidance is (`corridor report` prints how
# many trials each constraint needs).
description: Nightly Monte Carlo gate for entry guidance
confidence: 0.95
criteria:
  - name: heat-rate corridor held with 99.73 % (95 % one-sided lower bound)
    constraint: heat_rate
    probability_at_least: 0.9973
  - name: dynamic-pressure corridor held with 99.73 % (95 % one-sided lower bound)
    constraint: dynamic_pressure
    probability_at_least: 0.9973
  - name: normal-load corridor held with 99.73 % (95 % one-sided lower bound)
    constraint: normal_load
    probability_at_least: 0.9973
  - name: 99.865th percentile of the miss distance at most 5 km
    metric: miss_distance_m
    statistic: p99.865
    at_most: 5000
  - name: no failed trials
    metric: status
    statistic: nonzero
    at_most: 0
  - name: no solver failures
    metric: solver_failures
    statistic: sum
    at_most: 0
  - name: 99th percentile of the reference solve time below 0.5 s
    metric: cycles/reference_solve_s
    statistic: p99
    at_most: 0.5
  - name: 99th percentile of the tracking solve time below 0.05 s
    metric: cycles/tracking_solve_s
    statistic: p99
    at_most: 0.05
