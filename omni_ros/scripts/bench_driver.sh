#!/usr/bin/env bash
# Benchmarks omni_driver in simulation (paced to real time): odom/tf rates,
# driver CPU (% of one core) and cmd_vel -> wheel set point latency.
# Starts its own roscore on a private port, the driver, robot_state_publisher
# and a subscriber load like rviz's (odom, tf), then omni_driver_bench.
# Usage: omni_ros/scripts/bench_driver.sh [DURATION_S]   (after sourcing a
# devel or install space that contains omni_robot)
set -euo pipefail
export PATH=/usr/bin:$PATH
DURATION=${1:-60}
export ROS_MASTER_URI=http://localhost:${OMNI_BENCH_PORT:-11391}
PKG=$(rospack find omni_robot)
BIN=$(catkin_find --first-only omni_robot omni_driver 2>/dev/null || true)
BENCH=$(catkin_find --first-only omni_robot omni_driver_bench 2>/dev/null || true)
[[ -x "$BIN" && -x "$BENCH" ]] || { echo "omni_driver / omni_driver_bench not found (source the workspace)"; exit 1; }
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
roscore -p "${ROS_MASTER_URI##*:}" >/tmp/omni_bench_roscore.log 2>&1 & pids+=($!)
for _ in $(seq 50); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
rosparam load "$PKG/config/driver.yaml" /omni_driver
rosparam set /robot_description -t "$PKG/urdf/omni_robot.urdf"
"$BIN" __name:=omni_driver >/tmp/omni_bench_driver.log 2>&1 & DRIVER=$!; pids+=($DRIVER)
rosrun robot_state_publisher robot_state_publisher >/tmp/omni_bench_rsp.log 2>&1 & pids+=($!)
"$BENCH" _duration:="$DURATION" _driver_pid:="$DRIVER"
