#!/usr/bin/python3
"""Writes the synthetic campaign the report, check and compare tests use, and
the numbers those tests expect, computed here with numpy and scipy.

Run with Debian's interpreter (numpy 1.24, scipy 1.10):

    /usr/bin/python3 scripts/reports/make_fixture.py

It rewrites, under tests/reports/data/:

  fixture_attributes.csv      root attributes of the store: name,type,value
  fixture_trials.csv          the baseline /trials table; the header names
                              each column as path:type (inputs/<name> for
                              sampled inputs), one row per trial
  fixture_candidate.csv       the same table for a candidate campaign whose
                              heat-rate and dynamic-pressure margins are lower
  fixture_cycles.csv          the /cycles table
  fixture_trajectories.csv    retained trajectories, one row per sample
  report_expected.csv         expected report, criteria and compare numbers,
                              "case,field,v1,v2,..." as make_reference.py
                              writes them

The tests (tests/reports/store_fixture.h) turn the tables into an HDF5 store
with Corridor's own HDF5 layer and compare what `corridor report`, `check`
and `compare` compute from it with report_expected.csv; they never run
Python. The data are drawn from a fixed seed, so the files are reproducible.
"""

import math
import os
import sys

import numpy as np
import scipy
from scipy import stats

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_reference  # noqa: E402  (the reference implementations)

from reference_text import fmt

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "reports",
                   "data")

N = 400
SEED = 20261212
LIMITS = {"heat_rate": 1.5e6, "dynamic_pressure": 18000.0, "normal_load": 2.5}
TARGET = {"altitude_m": 25000.0, "longitude_deg": 100.0, "latitude_deg": 35.0,
          "flight_path_deg": -5.0, "heading_deg": 90.0}
PERCENTS = [1.0, 5.0, 50.0, 95.0, 99.0, 99.865]
CONFIDENCE = 0.95
TARGET_PROBABILITY = 0.9973
FOOTPRINT_RADIUS_KM = 6371.0088
CONSTRAINTS = ["heat_rate", "dynamic_pressure", "normal_load"]
FAILURES = {  # trial index: (status, reason, margins measured?)
    13: (1, "integrator failure: CVODE flag -4 (convergence test failed repeatedly)", False),
    77: (1, "integrator failure: CVODE flag -4 (convergence test failed repeatedly)", False),
    141: (1, "integrator failure: CVODE flag -4 (convergence test failed repeatedly)", False),
    205: (2, "guidance failure: reference solve primal_infeasible", True),
    233: (2, "guidance failure: reference solve primal_infeasible", True),
    310: (2, "guidance failure: reference solve primal_infeasible", True),
    389: (3, "exception: bank command out of range", False),
}


def haversine_m(lat, lon, lat0, lon0, radius_m=6371008.8):
    p, p0 = np.radians(lat), np.radians(lat0)
    dp = p - p0
    dl = np.radians(lon - lon0)
    a = np.sin(dp / 2) ** 2 + np.cos(p) * np.cos(p0) * np.sin(dl / 2) ** 2
    return 2 * radius_m * np.arcsin(np.sqrt(a))


def make_campaign(rng, margin_shift):
    """One campaign's /trials columns: dict name -> (type, values)."""
    idx = np.arange(N, dtype=np.int64)
    status = np.zeros(N, dtype=np.int64)
    reason = [""] * N
    for k, (s, r, _) in FAILURES.items():
        status[k] = s
        reason[k] = r
    inputs = {
        "initial_altitude_m": rng.normal(0.0, 500.0, N),
        "density": 1.0 + rng.normal(0.0, 0.05, N),
        "cl": 1.0 + rng.normal(0.0, 0.03, N),
        "cd": 1.0 + rng.normal(0.0, 0.03, N),
    }
    d, cl, cd = inputs["density"] - 1, inputs["cl"] - 1, inputs["cd"] - 1
    margins = {
        "heat_rate": 0.06 - 0.9 * d - 0.3 * cl + rng.normal(0, 0.02, N) + margin_shift[0],
        "dynamic_pressure": 0.15 - 1.2 * d + rng.normal(0, 0.03, N) + margin_shift[1],
        "normal_load": 0.2 + 2.0 * cd + rng.normal(0, 0.03, N),
    }
    measured = status == 0
    for k, (_, _, has_margins) in FAILURES.items():
        if not has_margins:
            for m in margins.values():
                m[k] = np.nan
    lat = 35.0 + rng.normal(0, 0.01, N) + 0.3 * cl
    lon = 100.0 + rng.normal(0, 0.02, N) - 0.1 * d
    cols = {}
    cols["trial_index"] = ("int64", idx)
    cols["status"] = ("int32", status)
    cols["failure_reason"] = ("string", reason)

    def masked(x):
        x = np.array(x, dtype=float)
        x[~measured] = np.nan
        return x

    final_alt = masked(25000.0 + rng.normal(0, 300.0, N))
    fpa = masked(-5.0 + rng.normal(0, 0.5, N))
    heading = masked(90.0 + rng.normal(0, 1.0, N))
    lat, lon = masked(lat), masked(lon)
    cols["final_time_s"] = ("double", masked(1600.0 + rng.normal(0, 20.0, N)))
    cols["final_altitude_m"] = ("double", final_alt)
    cols["final_longitude_deg"] = ("double", lon)
    cols["final_latitude_deg"] = ("double", lat)
    cols["final_speed_m_s"] = ("double", masked(900.0 + rng.normal(0, 15.0, N)))
    cols["final_flight_path_deg"] = ("double", fpa)
    cols["final_heading_deg"] = ("double", heading)
    cols["miss_distance_m"] = ("double", haversine_m(lat, lon, TARGET["latitude_deg"],
                                                     TARGET["longitude_deg"]))
    cols["altitude_error_m"] = ("double", final_alt - TARGET["altitude_m"])
    cols["flight_path_error_deg"] = ("double", fpa - TARGET["flight_path_deg"])
    cols["heading_error_deg"] = ("double", heading - TARGET["heading_deg"])
    cols["peak_heat_rate_W_m2"] = ("double", LIMITS["heat_rate"] * (1 - margins["heat_rate"]))
    cols["peak_dynamic_pressure_Pa"] = ("double", LIMITS["dynamic_pressure"] *
                                        (1 - margins["dynamic_pressure"]))
    cols["peak_normal_load_g"] = ("double", LIMITS["normal_load"] * (1 - margins["normal_load"]))
    cols["heat_load_J_m2"] = ("double", masked(4.0e8 + rng.normal(0, 1.0e7, N)))
    for c in CONSTRAINTS:
        cols["margin_" + c] = ("double", margins[c])
    calls = rng.poisson(80, N).astype(np.int64)
    fails = rng.choice([0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 2], N).astype(np.int64)
    cols["solver_calls"] = ("int32", calls)
    cols["solver_failures"] = ("int32", fails)
    tmax = rng.lognormal(math.log(0.05), 0.4, N)
    cols["solver_time_max_s"] = ("double", tmax)
    cols["solver_time_total_s"] = ("double", tmax * calls * 0.4)
    cols["wall_time_s"] = ("double", tmax * calls * 0.4 + rng.uniform(0.5, 1.5, N))
    for name, v in inputs.items():
        cols["inputs/" + name] = ("double", v)
    return cols


def write_table(name, cols):
    names = list(cols)
    with open(os.path.join(OUT, name), "w", encoding="utf-8") as f:
        f.write(",".join("%s:%s" % (n, cols[n][0]) for n in names) + "\n")
        n = len(cols[names[0]][1])
        for i in range(n):
            cells = []
            for c in names:
                t, v = cols[c]
                if t == "string":
                    assert "," not in v[i] and "\n" not in v[i]
                    cells.append(v[i])
                elif t in ("int64", "int32", "uint8"):
                    cells.append(str(int(v[i])))
                else:
                    cells.append(fmt(v[i]))
            f.write(",".join(cells) + "\n")


class Expected:
    def __init__(self):
        self.lines = []

    def add(self, case, field, values):
        if np.isscalar(values):
            values = [values]
        self.lines.append(",".join([case, field] + [fmt(v) for v in values]))

    def write(self, name):
        with open(os.path.join(OUT, name), "w", encoding="ascii") as f:
            f.write("# expected report numbers for the fixture campaign\n")
            f.write("# generated by scripts/reports/make_fixture.py with numpy %s, scipy %s\n" %
                    (np.__version__, scipy.__version__))
            f.write("\n".join(self.lines) + "\n")


def summary(e, case, values):
    v = np.asarray(values, dtype=float)
    ok = v[~np.isnan(v)]
    e.add(case, "count", len(ok))
    e.add(case, "nan_count", int(np.isnan(v).sum()))
    e.add(case, "mean", np.mean(ok))
    e.add(case, "std", np.std(ok, ddof=1))
    e.add(case, "min", np.min(ok))
    e.add(case, "max", np.max(ok))
    e.add(case, "percentiles", np.percentile(ok, PERCENTS))
    e.add(case, "sum", np.sum(ok))
    e.add(case, "nonzero", int(np.count_nonzero(ok)))


def cp_two_sided(k, n, c):
    a = 1 - c
    lower = 0.0 if k == 0 else stats.beta.ppf(a / 2, k, n - k + 1)
    upper = 1.0 if k == n else stats.beta.ppf(1 - a / 2, k + 1, n - k)
    return lower, upper


def cp_lower(k, n, c):
    return 0.0 if k == 0 else stats.beta.ppf(1 - c, k, n - k + 1)


def demonstration(target, c, failures):
    """Smallest n with cp_lower(n - failures, n, c) >= target (bisection)."""
    lo, hi = failures + 1, failures + 1
    while cp_lower(hi - failures, hi, c) < target:
        hi *= 2
    while lo < hi:
        mid = (lo + hi) // 2
        if cp_lower(mid - failures, mid, c) >= target:
            hi = mid
        else:
            lo = mid + 1
    return lo


def held(cols, c):
    status = cols["status"][1]
    if c == "all":
        return np.logical_and.reduce([held(cols, k) for k in CONSTRAINTS])
    m = cols["margin_" + c][1]
    with np.errstate(invalid="ignore"):
        return (status == 0) & (m >= 0)


def holm(p):
    p = np.asarray(p, dtype=float)
    m = len(p)
    order = np.argsort(p, kind="stable")
    adj = np.empty(m)
    running = 0.0
    for j, i in enumerate(order):
        running = max(running, min(1.0, (m - j) * p[i]))
        adj[i] = running
    return adj


def expected_report(e, cols, cycles):
    for name, (t, v) in cols.items():
        if t == "string":
            continue
        case = ("input:" + name[len("inputs/"):]) if name.startswith("inputs/") else \
            "metric:" + name
        summary(e, case, v)
    for name, (t, v) in cycles.items():
        if t != "string":
            summary(e, "cycles:" + name, v)
    n = N
    for c in CONSTRAINTS + ["all"]:
        k = int(held(cols, c).sum())
        lower, upper = cp_two_sided(k, n, CONFIDENCE)
        lo1 = cp_lower(k, n, CONFIDENCE)
        needed = demonstration(TARGET_PROBABILITY, CONFIDENCE, n - k)
        case = "constraint:" + c
        e.add(case, "held", k)
        e.add(case, "trials", n)
        e.add(case, "probability", k / n)
        e.add(case, "lower", lower)
        e.add(case, "upper", upper)
        e.add(case, "lower_one_sided", lo1)
        e.add(case, "demonstrated", 1 if lo1 >= TARGET_PROBABILITY else 0)
        e.add(case, "trials_needed_no_failures",
              math.ceil(math.log(1 - CONFIDENCE) / math.log(TARGET_PROBABILITY)))
        e.add(case, "trials_needed", needed)
        e.add(case, "additional_trials", max(0, needed - n) if lo1 < TARGET_PROBABILITY else 0)
    # Failures by (status, reason), most frequent first, ties by status.
    status = cols["status"][1]
    groups = {}
    for i in range(n):
        if status[i] != 0:
            groups.setdefault((int(status[i]), cols["failure_reason"][1][i]), []).append(i)
    ordered = sorted(groups.items(), key=lambda kv: (-len(kv[1]), kv[0]))
    for j, ((s, _), trials) in enumerate(ordered):
        e.add("failure:%d" % j, "status", s)
        e.add("failure:%d" % j, "trials", trials)
    for c in CONSTRAINTS:
        m = cols["margin_" + c][1]
        ok = np.where(~np.isnan(m))[0]
        worst = ok[np.argsort(m[ok], kind="stable")][:10]
        e.add("worst:margin_" + c, "trials", worst)
        e.add("worst:margin_" + c, "margins", m[worst])
    for c in CONSTRAINTS:
        m = cols["margin_" + c][1]
        for name, (t, v) in cols.items():
            if not name.startswith("inputs/"):
                continue
            keep = ~np.isnan(m) & ~np.isnan(v)
            res = stats.spearmanr(m[keep], v[keep])
            case = "spearman:margin_%s:%s" % (c, name[len("inputs/"):])
            e.add(case, "rho", res.correlation)
            e.add(case, "p_value", res.pvalue)
            e.add(case, "count", int(keep.sum()))
    # Footprint of the trials that did not fail.
    lat, lon = cols["final_latitude_deg"][1], cols["final_longitude_deg"][1]
    keep = (status == 0) & np.isfinite(lat) & np.isfinite(lon)
    rad = math.pi / 180
    east = FOOTPRINT_RADIUS_KM * (lon[keep] - TARGET["longitude_deg"]) * rad * \
        math.cos(TARGET["latitude_deg"] * rad)
    north = FOOTPRINT_RADIUS_KM * (lat[keep] - TARGET["latitude_deg"]) * rad
    cov = np.cov(np.vstack([east, north]), ddof=1)
    evals, evecs = np.linalg.eigh(cov)
    chi2 = stats.chi2.ppf(0.9973, 2)
    major = evecs[:, 1]
    angle = math.degrees(math.atan2(major[1], major[0]))
    angle = (angle + 90.0) % 180.0 - 90.0  # an axis, not a direction
    e.add("footprint", "count", int(keep.sum()))
    e.add("footprint", "mean", [east.mean(), north.mean()])
    e.add("footprint", "cov", [cov[0, 0], cov[0, 1], cov[1, 1]])
    e.add("footprint", "semi_axes", [math.sqrt(chi2 * evals[1]), math.sqrt(chi2 * evals[0])])
    e.add("footprint", "orientation_deg", angle)
    # Containment radii about the target and Mardia's normality statistics
    # (make_reference.py's independent implementations).
    e.add("footprint", "radii", np.percentile(np.hypot(east, north), [50.0, 90.0, 99.0]))
    e.add("footprint", "mardia", make_reference.mardia(east, north))
    h = math.radians(TARGET["heading_deg"])
    e.add("footprint", "downrange_first", east[0] * math.sin(h) + north[0] * math.cos(h))
    e.add("footprint", "crossrange_first", east[0] * math.cos(h) - north[0] * math.sin(h))
    # Sensitivity: standardized (rank) regression of each margin and the miss
    # distance on the inputs, and Monte Carlo filtering by constraint.
    names = sorted(n for n in cols if n.startswith("inputs/"))
    x = np.column_stack([cols[n][1] for n in names])
    for out in ["margin_" + c for c in CONSTRAINTS] + ["miss_distance_m"]:
        y = cols[out][1]
        for ranks in (False, True):
            coef, r2, count = make_reference.src(y, x, ranks)
            tag = "srrc" if ranks else "src"
            e.add("sensitivity:" + out, tag, coef)
            e.add("sensitivity:" + out, tag + "_r2", r2)
            e.add("sensitivity:" + out, "count", count)
    for c in CONSTRAINTS + ["all"]:
        ok = held(cols, c)
        for n in names:
            v = cols[n][1]
            keep = ~np.isnan(v)
            a, b = v[keep & ok], v[keep & ~ok]
            ks = stats.ks_2samp(a, b)
            e.add("filtering:%s:%s" % (c, n[len("inputs/"):]), "ks",
                  [ks.statistic, ks.pvalue, np.median(b) - np.median(a), len(a), len(b)])


def expected_compare(e, case, base, cand, cycles, alpha=0.05):
    p_all = []
    rows = []
    for c in CONSTRAINTS + ["all", "failed"]:
        if c == "failed":
            be, ce = int((base["status"][1] != 0).sum()), int((cand["status"][1] != 0).sum())
        else:
            be, ce = int((~held(base, c)).sum()), int((~held(cand, c)).sum())
        table = np.array([[ce, N - ce], [be, N - be]])
        expected = stats.contingency.expected_freq(table) if table.sum(axis=0).min() > 0 else \
            np.zeros((2, 2))
        if expected.min() < 5:
            p = stats.fisher_exact(table)[1]
            test = 1
        else:
            p = stats.chi2_contingency(table, correction=False)[1]
            test = 0
        name = c if c == "failed" else "violation_" + c
        rows.append(("rate:" + name, [be, ce, test, p], (ce - be) / N))
        p_all.append(p)
    dist = []
    for name, (t, v) in base.items():
        if t == "string" or name in ("trial_index", "status") or name.startswith("inputs/"):
            continue
        b = v[~np.isnan(v)]
        c = cand[name][1]
        c = c[~np.isnan(c)]
        mw = stats.mannwhitneyu(b, c, alternative="two-sided", method="asymptotic",
                                use_continuity=True)
        ks = stats.ks_2samp(b, c)
        gated = name.startswith("margin_") or name.startswith("peak_") or \
            name.startswith("solver_time_") or name in ("miss_distance_m", "heat_load_J_m2",
                                                         "solver_failures")
        dist.append((name, gated, mw, ks, 1.0 - mw.statistic / (len(b) * len(c))))
        if gated:
            p_all.append(mw.pvalue)
    # Both campaigns share the same /cycles table; its solve times are gated too.
    for name in ("reference_solve_s", "tracking_solve_s"):
        x = cycles[name][1]
        p_all.append(stats.mannwhitneyu(x, x, alternative="two-sided", method="asymptotic",
                                        use_continuity=True).pvalue)
    adj = holm(p_all)
    regressions = 0
    for j, (name, values, shift) in enumerate(rows):
        e.add(case + ":" + name, "counts_test_p", values)
        e.add(case + ":" + name, "p_adjusted", adj[j])
        reg = adj[j] <= alpha and shift > 0
        e.add(case + ":" + name, "regression", 1 if reg else 0)
        regressions += reg
    k = len(rows)
    for name, gated, mw, ks, pgreater in dist:
        cs = case + ":metric:" + name
        e.add(cs, "mann_whitney", [mw.statistic, mw.pvalue])
        e.add(cs, "ks", [ks.statistic, ks.pvalue])
        e.add(cs, "probability_candidate_greater", pgreater)
        if gated:
            worse_higher = not name.startswith("margin_")
            worse = pgreater > 0.5 if worse_higher else pgreater < 0.5
            reg = adj[k] <= alpha and worse
            e.add(cs, "p_adjusted", adj[k])
            e.add(cs, "regression", 1 if reg else 0)
            regressions += reg
            k += 1
    e.add(case, "regressions", regressions)


def main():
    rng = np.random.default_rng(SEED)
    base = make_campaign(rng, (0.0, 0.0))
    rng = np.random.default_rng(SEED)
    cand = make_campaign(rng, (-0.03, -0.02))
    write_table("fixture_trials.csv", base)
    write_table("fixture_candidate.csv", cand)

    attrs = [("corridor_version", "string", "0.1.0-fixture"),
             ("created_utc", "string", "2026-12-12T05:40:00Z"),
             ("seed", "int64", str(SEED)), ("trials_planned", "int64", str(N)),
             ("config_yaml", "string", "name: fixture"), ("mission_yaml", "string", "name: fixture"),
             ("guidance", "string", "online"), ("complete", "uint8", "1")]
    for c in CONSTRAINTS:
        units = {"heat_rate": "W_m2", "dynamic_pressure": "Pa", "normal_load": "g"}[c]
        attrs.append(("limit_%s_%s" % (c, units), "double", fmt(LIMITS[c])))
    for k, v in TARGET.items():
        attrs.append(("target_" + k, "double", fmt(v)))
    with open(os.path.join(OUT, "fixture_attributes.csv"), "w", encoding="ascii") as f:
        for a in attrs:
            f.write(",".join(a) + "\n")

    # Cycles: 6 guidance cycles for each of the first 60 trials.
    rng = np.random.default_rng(SEED + 1)
    trials = np.repeat(np.arange(60, dtype=np.int64), 6)
    m = len(trials)
    cycles = {
        "trial_index": ("int64", trials),
        "cycle": ("int32", np.tile(np.arange(6, dtype=np.int64), 60)),
        "time_s": ("double", np.tile(np.arange(6) * 20.0, 60)),
        "reference_solve_s": ("double", rng.lognormal(math.log(0.04), 0.5, m)),
        "tracking_solve_s": ("double", rng.lognormal(math.log(0.004), 0.3, m)),
        "reference_iterations": ("int32", rng.integers(8, 30, m)),
        "tracking_iterations": ("int32", rng.integers(5, 15, m)),
        "reference_status": ("string", ["optimal"] * m),
        "tracking_status": ("string", ["optimal"] * m),
        "fallback": ("uint8", np.zeros(m, dtype=np.int64)),
    }
    write_table("fixture_cycles.csv", cycles)

    # Trajectories of the first 20 trials that did not fail: bell-shaped
    # heat-rate, dynamic-pressure and load pulses that peak at the stored peaks.
    rows = {"trial_index": ("int64", []), "time_s": ("double", []),
            "altitude_m": ("double", []), "speed_m_s": ("double", []),
            "heat_rate_W_m2": ("double", []), "dynamic_pressure_Pa": ("double", []),
            "normal_load_g": ("double", [])}
    kept = [i for i in range(N) if base["status"][1][i] == 0][:20]
    for i in kept:
        tf = base["final_time_s"][1][i]
        t = np.linspace(0.0, tf, 61)
        pulse = np.exp(-((t - 0.35 * tf) / (0.15 * tf)) ** 2)
        rows["trial_index"][1].extend([i] * len(t))
        rows["time_s"][1].extend(t)
        rows["altitude_m"][1].extend(120000.0 - (120000.0 - 25000.0) * t / tf)
        rows["speed_m_s"][1].extend(7400.0 - (7400.0 - 900.0) * (t / tf) ** 1.5)
        rows["heat_rate_W_m2"][1].extend(base["peak_heat_rate_W_m2"][1][i] * pulse)
        rows["dynamic_pressure_Pa"][1].extend(base["peak_dynamic_pressure_Pa"][1][i] *
                                              np.exp(-((t - 0.6 * tf) / (0.2 * tf)) ** 2))
        rows["normal_load_g"][1].extend(base["peak_normal_load_g"][1][i] *
                                        np.exp(-((t - 0.6 * tf) / (0.2 * tf)) ** 2))
    write_table("fixture_trajectories.csv", {k: (t, np.array(v) if t != "string" else v)
                                            for k, (t, v) in rows.items()})

    e = Expected()
    expected_report(e, base, cycles)
    expected_compare(e, "compare_regressed", base, cand, cycles)
    expected_compare(e, "compare_improved", cand, base, cycles)
    expected_compare(e, "compare_same", base, base, cycles)
    e.write("report_expected.csv")


if __name__ == "__main__":
    main()
