# A smoke gate for small campaigns (tens to hundreds of trials), e.g. on every
# pull request: too few trials to demonstrate 99.73 %, so it asks for a
# 90 % one-sided lower bound of 0.9 on all constraints together and for
# sane terminal accuracy.
#
#   corridor check runs/smoke.h5 --criteria configs/criteria/smoke.yaml
description: Smoke gate for small campaigns
confidence: 0.90
criteria:
  - name: all path constraints held with 90 % (90 % one-sided lower bound)
    constraint: all
    probability_at_least: 0.90
  - name: median miss distance at most 5 km
    metric: miss_distance_m
    statistic: p50
    at_most: 5000
  - name: no failed trials
    metric: status
    statistic: nonzero
    at_most: 0
