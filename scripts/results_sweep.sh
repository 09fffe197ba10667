#!/usr/bin/env bash
# The off-default sweep of docs/results.md: ROBOTS simulated robots (omni
# plant, robot seeds 100, 101, ...), each calibrated once (omni calibrate,
# calibration seeds 200, 201, ...), then every route of config/waypoints/
# driven by each robot uncalibrated and calibrated under every control of
# CONTROLS, on run seeds 1..SEEDS (seeds no calibration saw). Ends with the
# worst case per route and control (scripts/sweep_table.py).
#   scripts/results_sweep.sh [OUT_DIR]     (default out/results_sweep; needs make build)
#   ROBOTS=10 SEEDS=10 JOBS=2 CONTROLS="default speed_tenth accel_tenth" (the defaults)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out="${1:-out/results_sweep}"
robots="${ROBOTS:-10}"
seeds="${SEEDS:-10}"
jobs="${JOBS:-$(nproc)}"
controls="${CONTROLS:-default speed_tenth accel_tenth}"
omni="$PWD/install/omni_robot/lib/omni_robot/omni"
share="$PWD/install/omni_robot/share/omni_robot/config"
mkdir -p "$out/robots"

# The limit sets, from the defaults (config/control.yaml) down to a tenth.
control_entry() {
  case "$1" in
    default) echo "{name: default}" ;;
    speed_fifth) echo "{name: speed_fifth, set: {limits.max_vx_m_s: 0.16, limits.max_vy_m_s: 0.16, limits.max_wz_rad_s: 0.6}}" ;;
    speed_tenth) echo "{name: speed_tenth, set: {limits.max_vx_m_s: 0.08, limits.max_vy_m_s: 0.08, limits.max_wz_rad_s: 0.3}}" ;;
    accel_tenth) echo "{name: accel_tenth, set: {limits.max_ax_m_s2: 0.15, limits.max_ay_m_s2: 0.15, limits.max_alpha_rad_s2: 0.6}}" ;;
    both_tenth) echo "{name: both_tenth, set: {limits.max_vx_m_s: 0.08, limits.max_vy_m_s: 0.08, limits.max_wz_rad_s: 0.3, limits.max_ax_m_s2: 0.15, limits.max_ay_m_s2: 0.15, limits.max_alpha_rad_s2: 0.6}}" ;;
    speed_tenth_track10) echo "{name: speed_tenth_track10, set: {limits.max_vx_m_s: 0.08, limits.max_vy_m_s: 0.08, limits.max_wz_rad_s: 0.3, estimator.gyro_bias_moving_tau_s: 10}}" ;;
    accel_tenth_track10) echo "{name: accel_tenth_track10, set: {limits.max_ax_m_s2: 0.15, limits.max_ay_m_s2: 0.15, limits.max_alpha_rad_s2: 0.6, estimator.gyro_bias_moving_tau_s: 10}}" ;;
    default_track10) echo "{name: default_track10, set: {estimator.gyro_bias_moving_tau_s: 10}}" ;;
    *) echo "results_sweep: unknown control '$1' (default speed_fifth speed_tenth accel_tenth both_tenth, and speed_tenth_track10 accel_tenth_track10 default_track10 with the moving bias tracker)" >&2; exit 2 ;;
  esac
}

for ((i = 0; i < robots; ++i)); do
  robot="$out/robots/r$i.yaml"
  "$omni" plant --seed $((100 + i)) --out "$robot"
  "$omni" calibrate --plant "$robot" --seed $((200 + i)) --out "$out/robots/r${i}_cal.yaml" \
    >"$out/robots/r${i}_cal.txt"
done

{
  echo "# Written by scripts/results_sweep.sh"
  echo "routes:"
  for route in "$share"/waypoints/*.yaml; do echo "  - $route"; done
  echo "robots:"
  for ((i = 0; i < robots; ++i)); do
    echo "  - {name: r$i, plant: robots/r$i.yaml}"
    echo "  - {name: r${i}_cal, plant: robots/r$i.yaml, calibration: robots/r${i}_cal.yaml}"
  done
  echo "controls:"
  for c in $controls; do echo "  - $(control_entry "$c")"; done
  echo "noise: [realistic]"
  echo "seeds: {first: 1, count: $seeds}"
} >"$out/sweep.yaml"

"$omni" sweep "$out/sweep.yaml" --jobs "$jobs" --quiet --json --csv "$out/sweep.csv" \
  >"$out/sweep.json"
for metric in max_cross_track_cm final_position_error_cm final_heading_error_deg; do
  echo
  echo "worst $metric, uncalibrated -> calibrated:"
  /usr/bin/python3 scripts/sweep_table.py "$out/sweep.json" --metric "$metric"
done
