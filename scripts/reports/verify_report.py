#!/usr/bin/python3
"""Recomputes the numbers of a `corridor report` JSON from the campaign store
itself, with h5py, numpy and scipy, and says whether they agree.

    corridor report CAMPAIGN.h5 --json > report.json
    /usr/bin/python3 scripts/reports/verify_report.py CAMPAIGN.h5 report.json

It checks, for every numeric /trials column, count, mean, std (ddof=1), min,
max and the percentiles (np.percentile, linear), and for every constraint the
held count and the two-sided Clopper-Pearson interval (scipy's Beta
quantiles) at the report's confidence. Exit 0 when everything agrees to
within 1e-9 relative, 1 with one line per disagreement otherwise. This is the
independent computation a reviewer can run on any store; the report tests
run it on their fixture when h5py is available.
"""

import json
import math
import sys

import h5py
import numpy as np
from scipy import stats

CONSTRAINTS = ["heat_rate", "dynamic_pressure", "normal_load"]


def close(a, b, rel=1e-9):
    if a is None or b is None:
        return a is None and (b is None or not math.isfinite(b))
    return abs(a - b) <= rel * abs(b) + 1e-12


def main(store_path, report_path):
    with open(report_path, encoding="utf-8") as f:
        report = json.load(f)
    problems = []
    with h5py.File(store_path, "r") as h5:
        trials = h5["trials"]
        columns = {}
        for name, ds in trials.items():
            if isinstance(ds, h5py.Dataset) and ds.dtype.kind in "fiub":
                columns[name] = np.asarray(ds[()], dtype=float)
        n = len(columns["trial_index"])
        if report["trials"] != n:
            problems.append("trials: report %s, store %d" % (report["trials"], n))
        failed = int((columns["status"] != 0).sum())
        if report["failed"] != failed:
            problems.append("failed: report %s, store %d" % (report["failed"], failed))
        if set(report["metrics"]) != set(columns):
            problems.append("metrics: report has %s, store has %s" %
                            (sorted(report["metrics"]), sorted(columns)))
        for name, values in columns.items():
            m = report["metrics"].get(name)
            if m is None:
                continue
            ok = values[~np.isnan(values)]
            if m["count"] != len(ok):
                problems.append("%s.count: %s vs %d" % (name, m["count"], len(ok)))
                continue
            if len(ok) == 0:
                continue
            expected = {"mean": np.mean(ok), "min": np.min(ok), "max": np.max(ok),
                        "std": np.std(ok, ddof=1) if len(ok) > 1 else float("nan")}
            for key, value in expected.items():
                if not close(m[key], value):
                    problems.append("%s.%s: report %r, numpy %r" % (name, key, m[key], value))
            for key, value in m["percentiles"].items():
                p = np.percentile(ok, float(key))
                if not close(value, p):
                    problems.append("%s.p%s: report %r, numpy %r" % (name, key, value, p))
        c = report["confidence"]
        status = columns["status"]
        held = {}
        with np.errstate(invalid="ignore"):
            for k in CONSTRAINTS:
                held[k] = (status == 0) & (columns["margin_" + k] >= 0)
        held["all"] = held["heat_rate"] & held["dynamic_pressure"] & held["normal_load"]
        for k, h in held.items():
            r = report["constraints"][k]
            x = int(h.sum())
            lower = 0.0 if x == 0 else stats.beta.ppf((1 - c) / 2, x, n - x + 1)
            upper = 1.0 if x == n else stats.beta.ppf(1 - (1 - c) / 2, x + 1, n - x)
            if r["held"] != x or r["trials"] != n:
                problems.append("%s: held %s of %s, store %d of %d" %
                                (k, r["held"], r["trials"], x, n))
            if not close(r["lower"], lower) or not close(r["upper"], upper):
                problems.append("%s: interval [%r, %r], scipy [%r, %r]" %
                                (k, r["lower"], r["upper"], lower, upper))
    for p in problems:
        print(p)
    print("verify_report: %s (%d metrics, %d constraints)" %
          ("agree" if not problems else "%d disagreements" % len(problems),
           len(report["metrics"]), len(report["constraints"])))
    return 0 if not problems else 1


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: verify_report.py CAMPAIGN.h5 REPORT.json")
    sys.exit(main(sys.argv[1], sys.argv[2]))
