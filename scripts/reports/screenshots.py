#!/usr/bin/python3
"""Renders the main plots of a report as PNG screenshots for docs/img/.

    scripts/reports/screenshots.py REPORT.html OUT_DIR [--chromium chromium] [--plots ID,...]

Each plot (<figure id="plot-ID"> in the page written by `corridor report
--out`) is cut out with its SVG into a page of its own and photographed by
headless Chromium at the SVG's own size; the PNGs are OUT_DIR/ID.png.
scripts/reports/screenshots.sh makes the campaign and the report first.
Standard library only.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

PLOTS = ["altitude_speed", "altitude_time", "ground_track", "footprint",
         "convergence_probability", "convergence_percentiles", "scatter_margin_heat_rate",
         "scatter_miss_distance_m", "history_heat_rate"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("report")
    ap.add_argument("out")
    ap.add_argument("--chromium", default=shutil.which("chromium") or "chromium")
    ap.add_argument("--plots", default=",".join(PLOTS),
                    help="comma-separated plot ids (default: the main plots)")
    args = ap.parse_args()
    html = open(args.report, encoding="utf-8").read()
    os.makedirs(args.out, exist_ok=True)
    missing = []
    with tempfile.TemporaryDirectory(prefix="corridor-shots-") as tmp:
        for plot in args.plots.split(","):
            m = re.search(r'<figure id="plot-%s"[^>]*>\s*(<svg.*?</svg>)' % re.escape(plot), html,
                          re.S)
            if not m:
                missing.append(plot)
                continue
            svg = m.group(1)
            box = re.search(r'viewBox="0 0 ([0-9.]+) ([0-9.]+)"', svg)
            width, height = (int(float(box.group(1))), int(float(box.group(2)))) if box else (960, 480)
            page = os.path.join(tmp, plot + ".html")
            with open(page, "w", encoding="utf-8") as f:
                f.write("<!DOCTYPE html><html><head><meta charset='utf-8'><style>"
                        "html,body{margin:0;background:#fff}svg{display:block;width:%dpx;"
                        "height:%dpx}</style></head><body>%s</body></html>" % (width, height, svg))
            png = os.path.abspath(os.path.join(args.out, plot + ".png"))
            subprocess.run([args.chromium, "--headless", "--no-sandbox", "--disable-gpu",
                            "--disable-background-networking", "--disable-component-update",
                            "--disable-sync", "--no-first-run", "--disable-extensions",
                            "--hide-scrollbars", "--user-data-dir=" + os.path.join(tmp, "profile"),
                            "--window-size=%d,%d" % (width, height), "--screenshot=" + png,
                            "file://" + page],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           timeout=120)
            print("wrote", png)
    if missing:
        print("not in the report: " + ", ".join(missing), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
