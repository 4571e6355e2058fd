#!/usr/bin/python3
"""The SCP part of the ablation table (docs/ablation.md, "Trajectory optimization").

Runs `corridor optimize MISSION --objective O --algorithm A --json` for every
row (seed mode, Corridor's default, and the default with one SCP addition
switched off), every objective and algorithm, on the benchmark mission and the
mission sweep (bench/core/scp/mission_sweep.csv), and prints Markdown tables.

Every non-seed row sets `discretization: exact` explicitly; seed mode runs the
trapezoid, as printed. Results are cached one JSON object per line in --cache,
so an interrupted run resumes; --markdown only re-prints from the cache.

Usage (from the repository root):
  scripts/ablation/scp_ablation.py --corridor build/corridor \
      --cache /tmp/scp-ablation.jsonl [--missions benchmark,sweep] > table.md
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

import yaml

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MISSION = os.path.join(ROOT, "configs", "missions", "rlv-entry.yaml")
SWEEP = os.path.join(ROOT, "bench", "core", "scp", "mission_sweep.csv")

OBJECTIVES = ["min-final-speed", "min-heat-load", "max-final-speed"]
ALGORITHMS = ["basic", "line-search", "trust-region"]

# Row name -> (optimizer overrides, the algorithms and objectives it changes;
# None = all). A row that would equal the default for a pair is not run and
# shows "= default".
ROWS = {
    "seed": ({"method": "seed"}, None, None),
    "default": ({"discretization": "exact"}, None, None),
    "no proximal term": ({"discretization": "exact", "proximal_weight": 0.0}, ["basic"], None),
    "no terminal continuation": ({"discretization": "exact", "terminal_continuation": False},
                                 None, None),
    "constant-control guess": ({"discretization": "exact", "initial_guess": "constant-control"},
                               None, None),
    "no step acceleration": ({"discretization": "exact", "step_acceleration": False}, ["basic"],
                             ["min-heat-load"]),
    "no terminal penalty": ({"discretization": "exact", "terminal_penalty": False},
                            ["trust-region"], None),
    "no infeasibility retries": ({"discretization": "exact", "infeasibility_retries": False},
                                 None, None),
    "no terminal error in merit": ({"discretization": "exact", "merit_terminal_weight": 0.0},
                                   ["line-search", "trust-region"], None),
    "seed with exact discretization": ({"method": "seed", "discretization": "exact"}, None, None),
}


def sweep_missions():
    with open(SWEEP) as f:
        lines = [l for l in f if not l.startswith("#")]
    return list(csv.DictReader(lines))


def mission_text(base, sweep_row, overrides):
    m = yaml.safe_load(base)
    if sweep_row:
        for key in ["altitude_m", "longitude_deg", "latitude_deg", "flight_path_deg",
                    "heading_deg"]:
            m["target"][key] = float(sweep_row[key])
        m["limits"]["dynamic_pressure_Pa"] = float(sweep_row["dynamic_pressure_Pa"])
        m["limits"]["normal_load_g"] = float(sweep_row["normal_load_g"])
        m["name"] = "rlv-entry-" + sweep_row["name"]
    m.setdefault("optimizer", {})
    for k, v in overrides.items():
        m["optimizer"][k] = v
    return yaml.safe_dump(m, sort_keys=False)


def run_one(corridor, text, objective, algorithm, timeout_s):
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write(text)
        path = f.name
    start = time.time()
    try:
        p = subprocess.run([corridor, "optimize", path, "--objective", objective, "--algorithm",
                            algorithm, "--json"], capture_output=True, text=True,
                           timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return {"status": "timeout", "converged": False, "wall_s": time.time() - start}
    finally:
        os.unlink(path)
    if p.returncode not in (0, 3) or not p.stdout.strip().startswith("{"):
        return {"status": f"exit {p.returncode}", "converged": False,
                "error": p.stderr.strip()[-300:], "wall_s": time.time() - start}
    j = json.loads(p.stdout)
    flown = j["limit_excess"]["flown"]
    return {
        "status": j["status"], "converged": j["converged"], "iterations": j["iterations"],
        "optimization_s": j["timing"]["optimization_s"], "socp_solves": j["timing"]["socp_solves"],
        "optimum": j["objective"]["value"], "unit": j["objective"]["unit"],
        "flown_miss_m": j["miss_distance_m"],
        "flown_altitude_error_m": j["terminal_errors"]["altitude_m"],
        "flown_excess": max(flown["heat_rate"], flown["dynamic_pressure"], flown["normal_load"]),
        "wall_s": time.time() - start,
    }


def fmt_objective(r):
    if "optimum" not in r:
        return "-"
    return f"{r['optimum']:.5g}" if r["unit"] == "J/m^2" else f"{r['optimum']:.2f}"


def fmt_cell(r):
    if r is None:
        return "= default"
    if "iterations" not in r:
        return r["status"]
    conv = "yes" if r["converged"] else r["status"]
    return (f"{conv} | {r['iterations']} | {r['optimization_s']:.1f} s | {fmt_objective(r)} | "
            f"{r['flown_miss_m'] / 1e3:.3g} km | {100 * r['flown_excess']:.2f} %")


def print_converged(cache, missions, rows, objectives, algorithms):
    print(f"| row | algorithm | converged, {' / '.join(objectives)}: default -> row | "
          "converged only with the row |")
    print("|---|---|---|---|")
    names = [m for m, _ in missions]
    for row in rows:
        if row == "default":
            continue
        for algorithm in algorithms:
            cells, gains = [], []
            for objective in objectives:
                flown = [m for m in names if (m, row, objective, algorithm) in cache and
                         (m, "default", objective, algorithm) in cache]
                if not flown:
                    cells.append("= default or not flown")
                    continue
                d = [cache[(m, "default", objective, algorithm)]["converged"] for m in flown]
                r = [cache[(m, row, objective, algorithm)]["converged"] for m in flown]
                cells.append(f"{sum(d)} -> {sum(r)} of {len(flown)}")
                gains += [f"{m} ({objective})" for m, x, y in zip(flown, d, r) if y and not x]
            if all(c.startswith("=") for c in cells):
                continue
            print(f"| {row} | {algorithm} | {' / '.join(cells)} | {', '.join(gains) or '-'} |")


def print_summary(cache, missions, rows, objectives, algorithms):
    print("| row | algorithm | objective | missions flown in both | converged: default / row | "
          "only the default converges | only the row converges | median iterations: default / row | wall time: default / row |")
    print("|---|---|---|---|---|---|---|---|---|")
    for row in rows:
        if row == "default":
            continue
        _, algs, objs = ROWS[row]
        for algorithm in algorithms:
            for objective in objectives:
                if (algs and algorithm not in algs) or (objs and objective not in objs):
                    continue
                pairs = [(cache[(m, "default", objective, algorithm)], cache[(m, row, objective,
                                                                               algorithm)], m)
                         for m, _ in missions
                         if (m, "default", objective, algorithm) in cache and
                         (m, row, objective, algorithm) in cache]
                if not pairs:
                    continue
                only_d = [m for d, r, m in pairs if d["converged"] and not r["converged"]]
                only_r = [m for d, r, m in pairs if r["converged"] and not d["converged"]]
                it_d = sorted(d.get("iterations", 0) for d, _, _ in pairs)[len(pairs) // 2]
                it_r = sorted(r.get("iterations", 0) for _, r, _ in pairs)[len(pairs) // 2]
                print(f"| {row} | {algorithm} | {objective} | {len(pairs)} | "
                      f"{sum(d['converged'] for d, _, _ in pairs)} / "
                      f"{sum(r['converged'] for _, r, _ in pairs)} | "
                      f"{', '.join(only_d) or '-'} | {', '.join(only_r) or '-'} | {it_d} / {it_r} | "
                      f"{sum(d['wall_s'] for d, _, _ in pairs):.0f} / "
                      f"{sum(r['wall_s'] for _, r, _ in pairs):.0f} s |")


def grid_cell(r):
    """One cell of the --grid table: iterations (or the status when not
    converged), the optimum and the flown miss."""
    if r is None:
        return "-"
    if "iterations" not in r:
        return f"**{r['status']}**"
    it = str(r["iterations"]) if r["converged"] else f"**{r['status']}** ({r['iterations']})"
    return f"{it}, {fmt_objective(r)}, {r['flown_miss_m'] / 1e3:.2g} km"


def print_grid(cache, missions, row, objectives, algorithms):
    short = {"min-final-speed": "min V", "min-heat-load": "min Q", "max-final-speed": "max V"}
    alg = {"basic": "basic", "line-search": "LS", "trust-region": "TR"}
    pairs = [(o, a) for o in objectives for a in algorithms]
    print("| mission | " + " | ".join(f"{short.get(o, o)} {alg.get(a, a)}" for o, a in pairs) + " |")
    print("|---|" + "---|" * len(pairs))
    for m, _ in missions:
        print(f"| {m} | " + " | ".join(grid_cell(cache.get((m, row, o, a))) for o, a in pairs) +
              " |")
    print("| converged | " + " | ".join(
        f"{sum(1 for m, _ in missions if cache.get((m, row, o, a), {}).get('converged'))} / "
        f"{len(missions)}" for o, a in pairs) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--corridor", default=os.path.join(ROOT, "build", "corridor"))
    ap.add_argument("--cache", required=True)
    ap.add_argument("--missions", default="benchmark,sweep")
    ap.add_argument("--rows", default=",".join(ROWS))
    ap.add_argument("--objectives", default=",".join(OBJECTIVES))
    ap.add_argument("--algorithms", default=",".join(ALGORITHMS))
    ap.add_argument("--timeout", type=float, default=900.0)
    ap.add_argument("--markdown", action="store_true", help="only print the tables from the cache")
    ap.add_argument("--grid", metavar="ROW",
                    help="only print one table from the cache: a line per mission, a cell per "
                         "objective and algorithm (iterations, optimum, flown miss) for ROW")
    ap.add_argument("--summary", action="store_true",
                    help="only print, from the cache, each row against the default: per algorithm "
                    "and objective, the missions flown in both, converged in each, and the "
                    "missions that converge in only one, and the wall time of the cells")
    ap.add_argument("--converged", action="store_true",
                    help="only print, from the cache, the converged counts of each row against the "
                    "default per algorithm and objective, summed over the missions")
    a = ap.parse_args()
    with open(MISSION) as f:
        base = f.read()
    missions = []
    if "benchmark" in a.missions.split(","):
        missions.append(("benchmark", None))
    if "sweep" in a.missions.split(","):
        missions += [(row["name"], row) for row in sweep_missions()]
    rows = a.rows.split(",")
    cache = {}
    if os.path.exists(a.cache):
        with open(a.cache) as f:
            for line in f:
                r = json.loads(line)
                cache[(r["mission"], r["row"], r["objective"], r["algorithm"])] = r
    objectives, algorithms = a.objectives.split(","), a.algorithms.split(",")
    if a.converged:
        print_converged(cache, missions, rows, objectives, algorithms)
        return
    if a.grid:
        print_grid(cache, missions, a.grid, objectives, algorithms)
        return
    if a.summary:
        print_summary(cache, missions, rows, objectives, algorithms)
        return
    for mission, sweep_row in missions:
        for objective in objectives:
            for algorithm in algorithms:
                for row in rows:
                    overrides, algs, objs = ROWS[row]
                    if (algs and algorithm not in algs) or (objs and objective not in objs):
                        continue
                    key = (mission, row, objective, algorithm)
                    if key in cache or a.markdown:
                        continue
                    r = run_one(a.corridor, mission_text(base, sweep_row, overrides), objective,
                                algorithm, a.timeout)
                    r.update(mission=mission, row=row, objective=objective, algorithm=algorithm)
                    cache[key] = r
                    with open(a.cache, "a") as f:
                        f.write(json.dumps(r) + "\n")
                    print(f"{mission} {objective} {algorithm} {row}: {fmt_cell(r)}",
                          file=sys.stderr, flush=True)
    # Tables: one per mission; a row per (objective, algorithm, ablation row).
    for mission, _ in missions:
        print(f"\n### {mission}\n")
        print("| objective | algorithm | row | converged | iterations | time | optimum | "
              "flown miss | flown limit excess |")
        print("|---|---|---|---|---|---|---|---|---|")
        for objective in objectives:
            for algorithm in algorithms:
                for row in rows:
                    _, algs, objs = ROWS[row]
                    applies = not ((algs and algorithm not in algs) or
                                   (objs and objective not in objs))
                    r = cache.get((mission, row, objective, algorithm))
                    if applies and r is None:
                        continue
                    print(f"| {objective} | {algorithm} | {row} | "
                          f"{fmt_cell(r if applies else None)}" +
                          (" | | | | | |" if not applies else " |"))


if __name__ == "__main__":
    main()
