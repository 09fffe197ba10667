#!/usr/bin/env bash
# Renders config/omni.rviz under Xvfb with the driver running in simulation
# and saves a screenshot (ImageMagick `import -window root`).
#   scripts/rviz_screenshot.sh [OUT.png]      (default /tmp/omni_rviz.png)
# Needs a sourced devel or install space with omni_robot (omni_driver), xvfb,
# xauth, imagemagick, rviz, robot_state_publisher. Starts its own roscore on a
# private port (OMNI_SHOT_PORT, default 11393) and stops everything it started.
# The robot drives a short arc, then gets a "2D Nav Goal"; the picture shows the robot model, the
# odom and base_link frames with names, the odometry and ground-truth paths, the active goal marker
# and the arena outline. OMNI_SHOT_ROUTE=1: a square route on `waypoints` instead (the picture is
# taken on its last leg). OMNI_SHOT_RVIZ=FILE: another rviz config (default config/omni.rviz).
set -euo pipefail
export PATH=/usr/bin:$PATH
export PYTHONNOUSERSITE=1
OUT=${1:-/tmp/omni_rviz.png}
export ROS_MASTER_URI=http://localhost:${OMNI_SHOT_PORT:-11393}
PKG=$(rospack find omni_robot)
DRIVER=$(catkin_find --first-only omni_robot omni_driver)
[[ -x "$DRIVER" ]] || { echo "omni_driver not found: source the workspace first"; exit 1; }
LOG=$(mktemp -d /tmp/omni_rviz_shot.XXXXXX)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

roscore -p "${ROS_MASTER_URI##*:}" >"$LOG/roscore.log" 2>&1 & pids+=($!)
for _ in $(seq 100); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
rosparam load "$PKG/config/driver.yaml" /omni_driver
rosparam set /robot_description -t "$PKG/urdf/omni_robot.urdf"
"$DRIVER" __name:=omni_driver >"$LOG/driver.log" 2>&1 & pids+=($!)
rosrun robot_state_publisher robot_state_publisher >"$LOG/rsp.log" 2>&1 & pids+=($!)
sleep 4   # gyro calibration (2 s of samples)

# rviz under Xvfb (software GL). Once it is up, the robot drives a short arc
# and gets a goal; the screenshot is taken while it drives to the goal.
RVIZ_CONFIG=${OMNI_SHOT_RVIZ:-$PKG/config/omni.rviz}
ROUTE=${OMNI_SHOT_ROUTE:-0}
export LOG OUT PKG RVIZ_CONFIG ROUTE
LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s "-screen 0 1280x800x24" bash -c '
  rviz -d "$RVIZ_CONFIG" >"$LOG/rviz.log" 2>&1 &
  RVIZ=$!
  sleep 8
  if [[ "$ROUTE" == 1 ]]; then
    # A 0.8 m square from the odom origin, heading held, then a turn to 90 deg at the end.
    rostopic pub -1 waypoints nav_msgs/Path "{header: {frame_id: odom}, poses: [
      {pose: {position: {x: 0.8, y: 0.0}, orientation: {w: 0.0}}},
      {pose: {position: {x: 0.8, y: 0.8}, orientation: {w: 0.0}}},
      {pose: {position: {x: -0.4, y: 0.8}, orientation: {w: 0.0}}},
      {pose: {position: {x: -0.4, y: -0.6}, orientation: {z: 0.7071, w: 0.7071}}}]}" >/dev/null 2>&1 &
    sleep 15
  else
    # rostopic needs a second or two to start on a loaded machine: 7 s give ~5 s of arc.
    timeout 7 rostopic pub -r 20 cmd_vel geometry_msgs/Twist "{linear: {x: 0.3, y: 0.1}, angular: {z: 0.8}}" >/dev/null 2>&1 || true
    # (pub -1 lingers 3 s after sending: in the background, the picture is taken on the way)
    rostopic pub -1 move_base_simple/goal geometry_msgs/PoseStamped \
      "{header: {frame_id: odom}, pose: {position: {x: -0.8, y: -0.8}, orientation: {z: 0.7071, w: 0.7071}}}" >/dev/null 2>&1 &
    sleep 4.5
  fi
  import -window root "$OUT"
  kill $RVIZ; wait $RVIZ 2>/dev/null || true
'
echo "screenshot: $OUT (logs in $LOG)"
