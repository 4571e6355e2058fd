#!/usr/bin/env python3
"""The "Measured" table of docs/guidance-details.md: single flights of the
benchmark mission under the shipped guidance defaults.

Usage: scripts/ablation/measured_flights.py [--corridor build/corridor]

Each row is one `corridor simulate configs/missions/rlv-entry.yaml ... --json`
flight; the table is printed as Markdown on stdout.
"""
import argparse
import json
import subprocess
import sys

FLIGHTS = [
    ("open loop on the reference, case 1", ["--guidance", "open-loop", "--dispersion", "case1"]),
    ("open loop on the reference, case 2", ["--guidance", "open-loop", "--dispersion", "case2"]),
    ("offline, case 1", ["--guidance", "offline", "--dispersion", "case1"]),
    ("offline, case 2", ["--guidance", "offline", "--dispersion", "case2"]),
    ("online, case 1", ["--guidance", "online", "--dispersion", "case1"]),
    ("online, case 2", ["--guidance", "online", "--dispersion", "case2"]),
] + [(f"online, mission change {k}", ["--guidance", "online", "--mission-change", f"case{k}"])
     for k in range(1, 5)] + [
    (f"online, navigation errors (seed {s})",
     ["--guidance", "online", "--dispersion", "table6_1_online", "--seed", str(s)]) for s in (1, 2)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--corridor", default="build/corridor")
    parser.add_argument("--mission", default="configs/missions/rlv-entry.yaml")
    args = parser.parse_args()
    print("| flight | miss | altitude error | flight-path / heading error | "
          "margins q, n, heat rate | lift-up heat margin | fallbacks |")
    print("|---|---|---|---|---|---|---|")
    for name, flags in FLIGHTS:
        out = subprocess.run([args.corridor, "simulate", args.mission, *flags, "--json"],
                             capture_output=True, text=True)
        if out.returncode != 0:
            sys.exit(f"{name}: corridor exited {out.returncode}: {out.stderr.strip()}")
        d = json.loads(out.stdout)
        e, m = d["terminal_errors"], d["margins"]
        fallbacks = sum(1 for c in d.get("cycles", []) if c.get("fallback"))
        alt = e["altitude_m"]
        alt_text = f"{alt:+.0f} m" if abs(alt) < 1000 else f"{alt / 1e3:+.1f} km"
        miss = d["miss_distance_m"]
        miss_text = f"{miss / 1e3:.2f} km" if miss < 10e3 else f"{miss / 1e3:.0f} km"
        print(f"| {name} | {miss_text} | {alt_text} | "
              f"{e['flight_path_deg']:+.2f} / {e['heading_deg']:+.2f} deg | "
              f"{m['dynamic_pressure']:+.3f}, {m['normal_load']:+.3f}, {m['heat_rate']:+.3f} | "
              f"{d['lift_up']['margin_heat_rate']:+.3f} | {fallbacks} |")


if __name__ == "__main__":
    main()
