#!/usr/bin/python3
"""Markdown table of an `omni sweep --json` report: the worst case per route
and control over every robot and seed, uncalibrated and calibrated side by
side (a robot whose name ends in `_cal` is a calibrated one, the naming of
scripts/results_sweep.sh). Standard library only.

usage: sweep_table.py SWEEP.json [--metric max_cross_track_cm|final_position_error_cm|
                                  final_heading_error_deg|odometry_drift_cm]
"""
import argparse
import json
from collections import OrderedDict


def worst_cells(report, metric):
    """{(route, control): {"uncal": (worst, misses), "cal": (worst, misses)}}."""
    table = OrderedDict()
    for c in report["cells"]:
        group = "cal" if c["robot"].endswith("_cal") else "uncal"
        key = (c["route"], c["control"])
        worst, misses = table.setdefault(key, {}).get(group, (0.0, 0))
        table[key][group] = (max(worst, c[metric]["worst"]), misses + c["not_reached"])
    return table


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("report")
    ap.add_argument("--metric", default="max_cross_track_cm")
    a = ap.parse_args()
    with open(a.report, encoding="utf-8") as f:
        report = json.load(f)
    table = worst_cells(report, a.metric)
    routes = list(OrderedDict.fromkeys(r for r, _ in table))
    controls = list(OrderedDict.fromkeys(c for _, c in table))
    print("| route | " + " | ".join(controls) + " |")
    print("|---" * (len(controls) + 1) + "|")
    for r in routes:
        cells = []
        for c in controls:
            groups = table.get((r, c), {})
            text = " -> ".join("%.2f" % groups[g][0] + ("" if groups[g][1] == 0 else
                                                        " (%d missed)" % groups[g][1])
                               for g in ("uncal", "cal") if g in groups)
            cells.append(text or "-")
        print("| %s | %s |" % (r, " | ".join(cells)))


if __name__ == "__main__":
    main()
