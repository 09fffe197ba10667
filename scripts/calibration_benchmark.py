#!/usr/bin/python3
"""Benchmark of `omni calibrate` (docs/calibration.md, its targets).

For each seed: a perturbed plant (robot.yaml with every follower's diameter
off by up to +-1.5 %, its contact point by up to +-3 mm per axis and its
rolling direction by up to +-1 deg, uniform), on top of the `realistic`
noise profile's own per-seed draws (datasheet IMU terms, follower errors).
`omni plant` then fixes that robot in one file (the perturbed geometry and
every drawn sensor term), so the robot calibrated is the robot driven. The
host keeps believing config/robot.yaml. Then:
  1. the paper's four tests uncalibrated on that robot (omni run --plant),
  2. omni calibrate on it, on a seed of its own (CALIBRATION_SEED_OFFSET +
     seed: the routine's noise is not the runs' noise), with E_max,syst
     before/after and the estimates against truth,
  3. the four tests again with the calibration (omni run --calibration), on
     the run seed: seeds the calibration never saw.
Prints Markdown tables (and writes them to --out). Commands are run with
argument vectors, never through a shell.

With --nominal the plant is config/robot.yaml itself (only the profile's
own draws): calibration on a robot built to its drawing.

usage: scripts/calibration_benchmark.py [--seeds N] [--first S] [--nominal] [--out FILE]
                                        [--bin DIR] [--config DIR] [--work DIR]
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys
import tempfile

import yaml

TESTS = ["square", "triangle", "centered_turn", "drive_forward"]
DIAMETER_MAX_REL = 0.015
POSITION_MAX_M = 0.003
DIRECTION_MAX_RAD = math.radians(1.0)
CALIBRATION_SEED_OFFSET = 100000


def perturbed_plant(robot_yaml, seed, path):
    """Writes a plant robot.yaml drawn for `seed`; returns the draws."""
    with open(robot_yaml) as f:
        robot = yaml.safe_load(f)
    rng = random.Random(1000003 * seed + 17)
    draws = []
    for fol in robot["followers"]["list"]:
        d_rel = rng.uniform(-DIAMETER_MAX_REL, DIAMETER_MAX_REL)
        dx = rng.uniform(-POSITION_MAX_M, POSITION_MAX_M)
        dy = rng.uniform(-POSITION_MAX_M, POSITION_MAX_M)
        dphi = rng.uniform(-DIRECTION_MAX_RAD, DIRECTION_MAX_RAD)
        fol["wheel_diameter_m"] = fol["wheel_diameter_m"] * (1.0 + d_rel)
        fol["position_m"] = [fol["position_m"][0] + dx, fol["position_m"][1] + dy]
        ux, uy = fol["rolling_direction"]
        c, s = math.cos(dphi), math.sin(dphi)
        fol["rolling_direction"] = [c * ux - s * uy, s * ux + c * uy]
        draws.append((d_rel, dx, dy, dphi))
    with open(path, "w") as f:
        f.write("# Perturbed plant for seed %d (scripts/calibration_benchmark.py)\n" % seed)
        yaml.safe_dump(robot, f, default_flow_style=None, sort_keys=False)
    return draws


def run_json(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode not in (0, 3):
        sys.stderr.write("failed (%d): %s\n%s\n" % (p.returncode, " ".join(cmd), p.stderr))
        raise SystemExit(1)
    return json.loads(p.stdout)


def run_checked(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.stderr.write("failed (%d): %s\n%s\n" % (p.returncode, " ".join(cmd), p.stderr))
        raise SystemExit(1)


def run_test(omni, config, test, plant, seed, calibration=None):
    cmd = [omni, "run", os.path.join(config, "waypoints", test + ".yaml"), "--plant", plant,
           "--seed", str(seed), "--json", "--quiet"]
    if calibration:
        cmd += ["--calibration", calibration]
    r = run_json(cmd)
    return r[0] if isinstance(r, list) else r


SQUARES = {
    "ccw": "units: m\nmode: centered_turn\nwaypoints:\n  - {x: 1, y: 0}\n  - {x: 1, y: 1}\n"
           "  - {x: 0, y: 1}\n  - {x: 0, y: 0, heading: 0}\n",
    "cw": "units: m\nmode: centered_turn\nwaypoints:\n  - {x: 0, y: 1}\n  - {x: 1, y: 1}\n"
          "  - {x: 1, y: 0}\n  - {x: 0, y: 0, heading: 0}\n",
}


def oracle_calibration(fitted_path, result, path):
    """The fitted file with every fitted value replaced by the plant's truth."""
    with open(fitted_path) as f:
        cal = yaml.safe_load(f)
    truth = {p["name"]: p["true"] for p in result["parameters"]}
    for k, fol in enumerate(cal["followers"]):
        for key in ("diameter_m", "direction_rad", "lever_arm_m"):
            fol[key]["value"] = truth["followers[%d].%s" % (k, key)]
    cal["gyro_z_scale"]["value"] = truth["gyro_z_scale"]
    with open(path, "w") as f:
        yaml.safe_dump(cal, f, default_flow_style=None, sort_keys=False)


def square_emax(omni, work, plant, seed, calibration):
    """E_max,syst of one CCW and one CW square driven by `omni run` (the return
    position error is the run's odometry drift)."""
    worst = 0.0
    for name, text in SQUARES.items():
        route = os.path.join(work, "umbmark_%s.yaml" % name)
        with open(route, "w") as f:
            f.write(text)
        r = run_json([omni, "run", route, "--plant", plant, "--seed", str(seed), "--json",
                      "--quiet", "--calibration", calibration])
        worst = max(worst, r["odometry_drift_m"])
    return worst


def metric(run, key):
    trial = run["trials"][0] if "trials" in run else run
    return trial[key]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first", type=int, default=1)
    ap.add_argument("--out", default="")
    ap.add_argument("--nominal", action="store_true", help="plant = config/robot.yaml")
    ap.add_argument("--bin", default="install/omni_robot/lib/omni_robot")
    ap.add_argument("--config", default="config")
    ap.add_argument("--work", default="")
    a = ap.parse_args()
    if a.seeds < 1 or a.seeds > 1000:
        ap.error("--seeds: expected 1..1000")
    omni = os.path.join(a.bin, "omni")
    work = a.work or tempfile.mkdtemp(prefix="omni_calib_bench_")
    os.makedirs(work, exist_ok=True)
    robot_yaml = os.path.join(a.config, "robot.yaml")

    rows = []
    for seed in range(a.first, a.first + a.seeds):
        plant = os.path.join(work, "plant_%d.yaml" % seed)
        cal = os.path.join(work, "calibration_%d.yaml" % seed)
        base = robot_yaml
        if not a.nominal:
            base = os.path.join(work, "perturbed_%d.yaml" % seed)
            perturbed_plant(robot_yaml, seed, base)
        run_checked([omni, "plant", "--plant", base, "--seed", str(seed), "--out", plant])
        before = {t: run_test(omni, a.config, t, plant, seed) for t in TESTS}
        c = run_json([omni, "calibrate", "--plant", plant,
                      "--seed", str(CALIBRATION_SEED_OFFSET + seed), "--out", cal, "--json"])
        after = {t: run_test(omni, a.config, t, plant, seed, cal) for t in TESTS}
        oracle = os.path.join(work, "oracle_%d.yaml" % seed)
        oracle_calibration(cal, c, oracle)
        c["square_emax_fitted_m"] = square_emax(omni, work, plant, seed, cal)
        c["square_emax_oracle_m"] = square_emax(omni, work, plant, seed, oracle)
        c["oracle_runs"] = {t: run_test(omni, a.config, t, plant, seed, oracle) for t in TESTS}
        rows.append((seed, before, c, after))
        zmax = max(abs(p["z"]) for p in c["parameters"])
        sys.stderr.write("seed %d: E %.2f -> %.2f mm, max |z| %.2f, routine %.1f s\n" %
                         (seed, 1e3 * c["umbmark_before_m"], 1e3 * c["umbmark_after_m"], zmax,
                          c["routine_s"]))

    out = []
    if a.nominal:
        out.append("Seeds %d..%d; plant: config/robot.yaml with the realistic profile's "
                   "draws only (omni plant --seed S)." % (a.first, a.first + a.seeds - 1))
    else:
        out.append("Seeds %d..%d; plant: followers off by up to %.1f %% (diameter), %.0f mm "
                   "(contact, per axis), %.0f deg (direction), plus the realistic profile's "
                   "draws (omni plant --plant PERTURBED --seed S)." % (a.first, a.first + a.seeds - 1, 100 * DIAMETER_MAX_REL,
                               1e3 * POSITION_MAX_M, math.degrees(DIRECTION_MAX_RAD)))
    out.append("Each robot is calibrated once, on seed %d + S; its runs use seed S, which "
               "the calibration never saw." % CALIBRATION_SEED_OFFSET)
    out.append("")
    out.append("### UMBmark and the routine")
    out.append("")
    out.append("| seed | E_max,syst before [mm] | after [mm] | reduction | same squares, "
               "fitted / true values [mm] | routine [s] | validation [s] | max abs z | "
               "params within 3 sigma |")
    out.append("|---|---|---|---|---|---|---|---|---|")
    reductions, inside_all, n_params, n_inside = [], 0, 0, 0
    per_param = {}
    for seed, _, c, _ in rows:
        red = c["umbmark_before_m"] / max(c["umbmark_after_m"], 1e-12)
        reductions.append(red)
        zs = [abs(p["z"]) for p in c["parameters"]]
        ok = sum(1 for z in zs if z < 3.0)
        for p in c["parameters"]:
            per_param.setdefault(p["name"], []).append(abs(p["z"]) < 3.0)
        n_params += len(zs)
        n_inside += ok
        inside_all += 1 if ok == len(zs) else 0
        out.append("| %d | %.2f | %.2f | %.1fx | %.2f / %.2f | %.1f | %.1f | %.2f | %d / %d |" %
                   (seed, 1e3 * c["umbmark_before_m"], 1e3 * c["umbmark_after_m"], red,
                    1e3 * c["square_emax_fitted_m"], 1e3 * c["square_emax_oracle_m"],
                    c["routine_s"], c["validation_s"], max(zs), ok, len(zs)))
    out.append("")
    tenfold = sum(1 for r in reductions if r >= 10.0)
    out.append("Reduced at least 10x on %d of %d seeds. "
               "'Same squares' drives one square each way with `omni run` and the fitted "
               "file, then with a file holding the plant's true values: the best any "
               "calibration could do on that robot (its random floor)." % (tenfold, len(rows)))
    out.append("")
    out.append("Reduction: worst %.1fx, median %.1fx. Seeds with every parameter within 3 "
               "sigma: %d of %d; parameters within 3 sigma: %d of %d (%.1f %%)." %
               (min(reductions), sorted(reductions)[len(reductions) // 2], inside_all, len(rows),
                n_inside, n_params, 100.0 * n_inside / max(n_params, 1)))
    out.append("")
    out.append("Per parameter, seeds within 3 sigma: " + ", ".join(
        "%s %d/%d" % (k, sum(v), len(v)) for k, v in per_param.items()) + ".")
    out.append("")
    out.append("### The paper's tests on these plants, uncalibrated -> calibrated "
               "(worst of %d seeds)" % len(rows))
    out.append("")
    out.append("Each cell: uncalibrated -> calibrated (with the plant's true values in "
               "the file instead: the floor no calibration can pass).")
    out.append("")
    out.append("| test | max cross-track [cm] | final position [cm] | final heading [deg] | "
               "odometry drift [% of distance] | all reached |")
    out.append("|---|---|---|---|---|---|")

    def run_of(r, which, t):
        return r[2]["oracle_runs"][t] if which == "oracle" else r[which][t]

    for t in TESTS:
        def worst(which, key, scale=1.0):
            return max(scale * metric(run_of(r, which, t), key) for r in rows)

        def drift(which):
            return max(metric(run_of(r, which, t), "odometry_drift_percent") for r in rows)

        def reached(which):
            return sum(1 for r in rows if metric(run_of(r, which, t), "reached"))

        def cell(fmt, f, *args):
            return (fmt + " -> " + fmt + " (" + fmt + ")") % (f(1, *args), f(3, *args),
                                                          f("oracle", *args))

        out.append("| %s | %s | %s | %s | %s | %d -> %d |" %
                   (t, cell("%.2f", worst, "max_cross_track_error_m", 100),
                    cell("%.2f", worst, "final_position_error_m", 100),
                    cell("%.2f", worst, "final_heading_error_deg"), cell("%.3f", drift),
                    reached(1), reached(3)))
    text = "\n".join(out) + "\n"
    sys.stdout.write(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
