"""Prints the demo's two runs of the paper's square side by side with the
paper's published figures (docs/results.md). Standard library only.

usage: demo_table.py UNCALIBRATED.json CALIBRATED.json
"""
import json
import sys

# The paper's square (Sec. IV.B.3.a, Fig. 8): max |error| 10.4 cm in x,
# 12.24 cm in y, stopped at (-11.27, -10.3) cm, i.e. 15.27 cm from its goal.
PAPER = {
    "max_abs_error_x_m": 0.1040,
    "max_abs_error_y_m": 0.1224,
    "final_position_error_m": 0.1527,
}
ROWS = [
    ("max cross-track error", "max_cross_track_error_m", 100.0, "cm"),
    ("max |error| along x", "max_abs_error_x_m", 100.0, "cm"),
    ("max |error| along y", "max_abs_error_y_m", 100.0, "cm"),
    ("final position error", "final_position_error_m", 100.0, "cm"),
    ("final heading error", "final_heading_error_deg", 1.0, "deg"),
    ("odometry drift", "odometry_drift_m", 100.0, "cm"),
]
TARGET_CM = 1.0  # an order of magnitude under the paper's 12 cm


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    runs = []
    for path in argv[1:]:
        with open(path, encoding="utf-8") as f:
            runs.append(json.load(f))
    print()
    print(f"{'':28}{'paper':>10}{'uncalibrated':>15}{'calibrated':>13}")
    for label, key, scale, unit in ROWS:
        paper = f"{PAPER[key] * scale:.2f}" if key in PAPER else "-"
        cells = [f"{r[key] * scale:.2f}" for r in runs]
        print(f"  {label:26}{paper:>10}{cells[0]:>15}{cells[1]:>13}  {unit}")
    reached = ["yes" if r["reached"] else "NO" for r in runs]
    print(f"  {'reached every waypoint':26}{'-':>10}{reached[0]:>15}{reached[1]:>13}")
    worst = max(runs[1]["max_cross_track_error_m"], runs[1]["final_position_error_m"]) * 100
    verdict = "meets" if worst <= TARGET_CM else "MISSES"
    print(f"\nCalibrated, the robot {verdict} the {TARGET_CM:.0f} cm target "
          f"(worst of cross-track and final position: {worst:.2f} cm).")


if __name__ == "__main__":
    main(sys.argv)
