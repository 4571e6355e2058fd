#!/usr/bin/python3
"""Campaign figures for docs/guidance.md and docs/ablation.md, read from stores.

Usage: campaign_figures.py [--common-trials] LABEL=STORE.h5 [LABEL=STORE.h5 ...]

--common-trials restricts every store to the trial indices stored in all of
them (a campaign still running or stopped early against a complete one of
the same seed and trial count: the same draws).

Prints one Markdown table with a column per store. "Attainable" and
"reachable" use the stored lift-up bounds (heat-rate margin >= 0, range
margin > 0), as docs/guidance-details.md defines them.
"""
import sys

import h5py
import numpy as np


def trial_indices(path):
    with h5py.File(path, "r") as f:
        return set(int(i) for i in f["trials"]["trial_index"][:])


class _Subset:
    """A group's datasets restricted to the rows whose trial is kept."""

    def __init__(self, group, keep):
        self.group = group
        self.rows = None if keep is None else np.isin(group["trial_index"][:], sorted(keep))

    def __getitem__(self, name):
        d = self.group[name]
        return d if self.rows is None else _Rows(d, self.rows)


class _Rows:
    def __init__(self, dataset, rows):
        self.dataset = dataset
        self.rows = rows

    def __getitem__(self, key):
        return self.dataset[key][self.rows]


def figures(path, keep=None):
    f = h5py.File(path, "r")
    t = _Subset(f["trials"], keep)
    c = _Subset(f["cycles"], keep)
    mq = t["margin_heat_rate"][:]
    mp = t["margin_dynamic_pressure"][:]
    mn = t["margin_normal_load"][:]
    miss = t["miss_distance_m"][:]
    dh = t["altitude_error_m"][:]
    att = t["lift_up_margin_heat_rate"][:] >= 0.0
    reach = t["lift_up_range_margin_m"][:] > 0.0
    status = [s.decode() for s in c["tracking_status"][:]]
    fallback = c["fallback"][:]
    it = c["tracking_iterations"][:]
    ts = c["tracking_solve_s"][:]
    rs = c["reference_solve_s"][:]
    wall = t["wall_time_s"][:]
    n = len(miss)
    return {
        "trials": f"{n}",
        "failed trials": f"{int(np.sum(t['status'][:] != 0))}",
        "all three limits held": f"{int(np.sum((mq >= 0) & (mp >= 0) & (mn >= 0)))}",
        "heat rate / q / n held": f"{int(np.sum(mq >= 0))} / {int(np.sum(mp >= 0))} / {int(np.sum(mn >= 0))}",
        "heat rate held where attainable": f"{int(np.sum((mq >= 0) & att))} of {int(np.sum(att))}",
        "reachable within 10 km / 3 km": f"{int(np.sum(reach & (miss < 10e3)))} / {int(np.sum(reach & (miss < 3e3)))} of {int(np.sum(reach))}",
        "median miss (all / reachable)": f"{np.median(miss) / 1e3:.2f} / {np.median(miss[reach]) / 1e3:.2f} km",
        "median abs altitude error": f"{np.median(np.abs(dh)):.0f} m",
        "fallbacks (cycles)": f"{int(np.sum(fallback))} of {len(fallback)}",
        "tracking QCQPs not optimal": f"{sum(1 for s in status if s != 'optimal')}",
        "median tracking IPM iterations": f"{np.median(it):.0f}",
        "tracking solve median / max": f"{np.median(ts):.3f} / {np.max(ts):.2f} s",
        "reference solve median / max": f"{np.median(rs):.3f} / {np.max(rs):.2f} s",
        "trial wall time median": f"{np.median(wall):.1f} s",
    }


def main():
    args = sys.argv[1:]
    common = "--common-trials" in args
    stores = [a.split("=", 1) for a in args if a != "--common-trials"]
    keep = None
    if common:
        keep = set.intersection(*(trial_indices(path) for _, path in stores))
    cols = [(label, figures(path, keep)) for label, path in stores]
    keys = list(cols[0][1].keys())
    print("| | " + " | ".join(label for label, _ in cols) + " |")
    print("|---|" + "---|" * len(cols))
    for k in keys:
        print(f"| {k} | " + " | ".join(fig[k] for _, fig in cols) + " |")


if __name__ == "__main__":
    main()
