# A stricter gate for a release campaign (10 000 trials or more): all three
# path constraints together at 99.73 % with 99 % confidence (one-sided
# Clopper-Pearson lower bound), tighter terminal accuracy and solver timing.
#
#   corridor check runs/release.h5 --criteria configs/criteria/release.yaml --junit release.xml
description: Release gate
confidence: 0.99
criteria:
  - name: all path constraints held with 99.73 % (99 % one-sided lower bound)
    constraint: all
    probability_at_least: 0.9973
  - name: worst heat-rate margin not below -2 %
    metric: margin_heat_rate
    statistic: min
    at_least: -0.02
  - name: 99.865th percentile of the miss distance at most 3 km
    metric: miss_distance_m
    statistic: p99.865
    at_most: 3000
  - name: mean miss distance at most 1 km
    metric: miss_distance_m
    statistic: mean
    at_most: 1000
  - name: 99.865th percentile of the final altitude error within 500 m
    metric: altitude_error_m
    statistic: p99.865
    at_least: -500
    at_most: 500
  - name: no failed trials
    metric: status
    statistic: nonzero
    at_most: 0
  - name: no solver failures
    metric: solver_failures
    statistic: sum
    at_most: 0
  - name: longest single solve at most 1 s
    metric: solver_time_max_s
    statistic: max
    at_most: 1.0
  - name: 99th percentile of the reference solve time below 0.3 s
    metric: cycles/reference_solve_s
    statistic: p99
    at_most: 0.3
