#!/usr/bin/python3
"""Checks that two campaign stores hold the same results apart from timing.

    /usr/bin/python3 scripts/plugins/compare_stores.py BEFORE.h5 AFTER.h5 [--trials N]

Compares, bit for bit, every /trials and /cycles column except the timing
ones (wall_time_s, solver_time_*, *_solve_s), the nominal trajectory and
every retained trajectory, over the first N trials of both (default: all of
the shorter). Exits 0 when equal, 1 with the differing columns otherwise.
Used to show that the one-trial-loop refactoring (docs/plugins.md) left
results unchanged.
"""
import sys

import h5py
import numpy as np

TIMING = {"wall_time_s", "solver_time_max_s", "solver_time_total_s", "reference_solve_s",
          "tracking_solve_s"}


def main(argv):
    args = [a for a in argv if not a.startswith("--")]
    limit = None
    if "--trials" in argv:
        limit = int(argv[argv.index("--trials") + 1])
        args.remove(str(limit))
    before, after = (h5py.File(p, "r") for p in args[:2])
    bt, at = before["trials"], after["trials"]
    n = min(len(bt["trial_index"]), len(at["trial_index"]))
    if limit is not None:
        n = min(n, limit)
    bi, ai = bt["trial_index"][:], at["trial_index"][:]
    bo, ao = np.argsort(bi)[:n], np.argsort(ai)[:n]
    if not np.array_equal(bi[bo], ai[ao]):
        print("the stores hold different trial indices")
        return 1
    keep = set(bi[bo].tolist())
    bad = []
    compared = 0
    columns = []
    bt.visititems(lambda name, obj: columns.append(name) if isinstance(obj, h5py.Dataset) else None)
    for name in columns:
        if name.split("/")[-1] in TIMING or name not in at:
            continue
        a, b = bt[name][:][bo], at[name][:][ao]
        compared += 1
        if not np.array_equal(a, b, equal_nan=a.dtype.kind == "f"):
            bad.append("trials/" + name)
    bc, ac = before["cycles"], after["cycles"]
    bsel = np.isin(bc["trial_index"][:], list(keep))
    asel = np.isin(ac["trial_index"][:], list(keep))
    border = np.lexsort((bc["cycle"][:][bsel], bc["trial_index"][:][bsel]))
    aorder = np.lexsort((ac["cycle"][:][asel], ac["trial_index"][:][asel]))
    for name in bc:
        if name in TIMING or name not in ac:
            continue
        a, b = bc[name][:][bsel][border], ac[name][:][asel][aorder]
        compared += 1
        if a.shape != b.shape or not np.array_equal(a, b):
            bad.append("cycles/" + name)
    for name in before["nominal"]:
        compared += 1
        if not np.array_equal(before["nominal"][name][:], after["nominal"][name][:]):
            bad.append("nominal/" + name)
    shared = sorted(set(before["trajectories"]) & set(after["trajectories"]))
    shared = [s for s in shared if int(s) in keep]
    for t in shared:
        for name in before["trajectories"][t]:
            compared += 1
            if not np.array_equal(before["trajectories"][t][name][:],
                                  after["trajectories"][t][name][:]):
                bad.append(f"trajectories/{t}/{name}")
    print(f"{n} trials, {compared} columns compared, {len(shared)} shared trajectories: "
          + ("equal" if not bad else "DIFFERENT: " + ", ".join(bad)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
