#!/usr/bin/python3
"""Prints the docs/plugins.md comparison table of campaign stores.

    /usr/bin/python3 scripts/plugins/campaign_table.py NAME=STORE.h5 [NAME=STORE.h5 ...]

Per store: trials, failed trials, median and 95th percentile of the miss
distance and of the absolute altitude, flight-path and heading errors, the
fraction of trials violating each path limit, the median peak loads, and the
median wall time per trial.
"""
import sys

import h5py
import numpy as np


def row(name, path):
    t = h5py.File(path, "r")["trials"]
    v = lambda k: t[k][:]
    q = lambda x, p: np.percentile(x, p)
    miss = v("miss_distance_m") / 1e3
    alt = np.abs(v("altitude_error_m")) / 1e3
    fpa = np.abs(v("flight_path_error_deg"))
    hdg = np.abs(v("heading_error_deg"))
    return [name, len(miss), int(np.sum(v("status") != 0)),
            f"{q(miss, 50):.2f} / {q(miss, 95):.2f}",
            f"{q(alt, 50):.2f} / {q(alt, 95):.2f}",
            f"{q(fpa, 50):.2f} / {q(fpa, 95):.2f}",
            f"{q(hdg, 50):.1f} / {q(hdg, 95):.1f}",
            f"{np.mean(v('margin_heat_rate') < 0):.3f}",
            f"{np.mean(v('margin_dynamic_pressure') < 0):.3f}",
            f"{np.mean(v('margin_normal_load') < 0):.3f}",
            f"{q(v('peak_heat_rate_W_m2') / 1e3, 50):.1f}",
            f"{q(v('peak_dynamic_pressure_Pa') / 1e3, 50):.2f}",
            f"{q(v('peak_normal_load_g'), 50):.2f}",
            f"{q(v('wall_time_s'), 50):.2f}"]


HEAD = ["guidance", "trials", "failed", "miss km (median / 95 %)", "abs. altitude error km",
        "abs. flight-path error deg", "abs. heading error deg", "heat-rate violations",
        "dyn. pressure violations", "normal-load violations", "median peak heat kW/m^2",
        "median peak q kPa", "median peak load g", "median wall time per trial s"]

rows = [row(*a.split("=", 1)) for a in sys.argv[1:]]
print("| " + " | ".join(HEAD) + " |")
print("|" + "---|" * len(HEAD))
for r in rows:
    print("| " + " | ".join(str(x) for x in r) + " |")
