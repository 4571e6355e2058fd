#!/usr/bin/python3
"""Paired counts of two stores of the same campaign (same seed, same draws).

Usage: paired_counts.py BASELINE.h5 CANDIDATE.h5

For each yes/no outcome of docs/ablation.md's campaign tables (all three
limits held, reachable target within 10 km and within 3 km), prints the
trials where only the baseline or only the candidate has it and the exact
two-sided McNemar p-value on those discordant pairs (a binomial test with
p = 1/2). `corridor compare` tests the rates as unpaired proportions; the
draws are the same trial by trial, so the paired test is the sharper one.
"""
import sys
from math import comb

import h5py
import numpy as np


def outcomes(path):
    with h5py.File(path, "r") as f:
        t = f["trials"]
        order = np.argsort(t["trial_index"][:])
        idx = t["trial_index"][:][order]
        g = {k: t[k][:][order] for k in ["margin_heat_rate", "margin_dynamic_pressure",
                                         "margin_normal_load", "miss_distance_m",
                                         "lift_up_range_margin_m"]}
    reach = g["lift_up_range_margin_m"] > 0.0
    return idx, {
        "all three limits held": (g["margin_heat_rate"] >= 0) & (g["margin_dynamic_pressure"] >= 0)
        & (g["margin_normal_load"] >= 0),
        "reachable within 10 km": reach & (g["miss_distance_m"] < 10e3),
        "reachable within 3 km": reach & (g["miss_distance_m"] < 3e3),
    }


def mcnemar_p(b, c):
    n = b + c
    if n == 0:
        return 1.0
    k = min(b, c)
    return min(1.0, 2.0 * sum(comb(n, i) for i in range(k + 1)) / 2.0**n)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().split("\n")[2])
    ib, b = outcomes(sys.argv[1])
    ic, c = outcomes(sys.argv[2])
    common, kb, kc = np.intersect1d(ib, ic, return_indices=True)
    print(f"{len(common)} common trials")
    print("| outcome | baseline | candidate | only baseline | only candidate | McNemar p |")
    print("|---|---|---|---|---|---|")
    for name in b:
        x, y = b[name][kb], c[name][kc]
        only_b, only_c = int(np.sum(x & ~y)), int(np.sum(~x & y))
        print(f"| {name} | {int(np.sum(x))} | {int(np.sum(y))} | {only_b} | {only_c} "
              f"| {mcnemar_p(only_b, only_c):.2g} |")


if __name__ == "__main__":
    main()
