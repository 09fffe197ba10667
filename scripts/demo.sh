#!/usr/bin/env bash
# The main job (`make demo`): one simulated robot, calibrated once, then the
# paper's square driven uncalibrated and calibrated on a seed the
# calibration never saw, printed side by side with the paper's figures.
#   scripts/demo.sh [OUT_DIR]      (default out/demo; needs `make build`)
# Writes OUT_DIR/robot.yaml (the robot), OUT_DIR/calibration.yaml, and each
# run's CSV and plots under OUT_DIR/uncalibrated and OUT_DIR/calibrated.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out="${1:-out/demo}"
omni="install/omni_robot/lib/omni_robot/omni"
route="install/omni_robot/share/omni_robot/config/waypoints/square.yaml"
robot_seed=1        # draws the robot's sensor errors (omni plant)
calibration_seed=101
run_seed=1          # the run's noise: not the calibration's
mkdir -p "$out"

echo "1. One simulated robot: omni plant --seed $robot_seed --out $out/robot.yaml"
"$omni" plant --seed "$robot_seed" --out "$out/robot.yaml"
echo "2. Calibrating it (the routine of docs/calibration.md, seed $calibration_seed)"
"$omni" calibrate --plant "$out/robot.yaml" --seed "$calibration_seed" \
  --out "$out/calibration.yaml" >"$out/calibration.txt"
echo "   fit and before/after check: $out/calibration.txt"
echo "3. The paper's square, seed $run_seed, uncalibrated and calibrated"
"$omni" run "$route" --plant "$out/robot.yaml" --seed "$run_seed" \
  --out "$out/uncalibrated" --json --quiet >"$out/uncalibrated.json"
"$omni" run "$route" --plant "$out/robot.yaml" --seed "$run_seed" \
  --calibration "$out/calibration.yaml" --out "$out/calibrated" --json --quiet \
  >"$out/calibrated.json"
/usr/bin/python3 scripts/demo_table.py "$out/uncalibrated.json" "$out/calibrated.json"
echo
echo "Plots: $out/uncalibrated/ and $out/calibrated/ (SVG); the robot: $out/robot.yaml"
