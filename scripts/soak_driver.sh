#!/usr/bin/env bash
# Soak test of the simulated ROS driver: scripts/soak_driver.sh MINUTES
# Starts a private ROS master (random port, never 11311) and sim.launch
# (omni_driver on the Bullet backend, no rviz), then for MINUTES drives it with
# random cmd_vel at 20 Hz, a random goal every ~7 s, a random path every ~19 s,
# and service calls (reset_odometry, emergency_stop on/off) every ~3 s.
# Prints the driver's RSS at the start and the end, the odom rate of every
# minute and the worst gap between two odom messages. Needs `make build`.
set -euo pipefail
minutes=${1:?usage: scripts/soak_driver.sh MINUTES}
[[ $minutes =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "soak: MINUTES must be a number" >&2; exit 2; }
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export PATH=/usr/bin:/bin:$PATH PYTHONNOUSERSITE=1
set +u
# shellcheck disable=SC1091
source install/setup.bash
set -u
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI=http://localhost:$port ROS_HOME=${TMPDIR:-/tmp}/omni_soak_$port
mkdir -p "$ROS_HOME"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  sleep 2
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
roscore -p "$port" >"$ROS_HOME/roscore.log" 2>&1 &
pids+=($!)
roslaunch -p "$port" --wait omni_robot sim.launch rviz:=false >"$ROS_HOME/launch.log" 2>&1 &
pids+=($!)
driver=""
for _ in $(seq 1 60); do
  driver=$(pgrep -f -n "lib/omni_robot/omni_driver __name:=omni_driver" || true)
  [[ -n $driver ]] && rostopic list 2>/dev/null | grep -q '^/odom$' && break
  sleep 1
done
[[ -n $driver ]] || { echo "soak: omni_driver did not start; see $ROS_HOME/launch.log" >&2; exit 1; }
echo "soak: master $ROS_MASTER_URI, omni_driver pid $driver, $minutes min"
/usr/bin/python3 - "$minutes" "$driver" <<'PY'
import math, random, sys, time
import rospy
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Odometry, Path
from std_srvs.srv import Empty, SetBool

minutes, pid = float(sys.argv[1]), int(sys.argv[2])

def rss_kb():
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return -1

rospy.init_node("omni_soak", anonymous=True, disable_signals=True)
stamps = []
rospy.Subscriber("/odom", Odometry, lambda m: stamps.append(time.monotonic()), queue_size=100, tcp_nodelay=True)
cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
goal = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=1)
path = rospy.Publisher("/waypoints", Path, queue_size=1)
rospy.wait_for_service("/omni_driver/reset_odometry", timeout=30)
reset = rospy.ServiceProxy("/omni_driver/reset_odometry", Empty)
estop = rospy.ServiceProxy("/omni_driver/emergency_stop", SetBool)
rng = random.Random(12)
time.sleep(2.0)
rss0 = rss_kb()
t0 = time.monotonic()
end = t0 + 60.0 * minutes
next_goal, next_path, next_srv = t0 + 7, t0 + 19, t0 + 3
calls = {"cmd_vel": 0, "goal": 0, "path": 0, "reset_odometry": 0, "emergency_stop": 0, "failed": 0}
tick = t0
def pose(x, y, yaw):
    p = PoseStamped()
    p.header.frame_id = "odom"
    p.pose.position.x, p.pose.position.y = x, y
    p.pose.orientation.z, p.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return p
while True:
    now = time.monotonic()
    if now >= end:
        break
    t = Twist()
    t.linear.x, t.linear.y = rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)
    t.angular.z = rng.uniform(-2.0, 2.0)
    if rng.random() < 0.3:
        cmd.publish(t)  # otherwise silence: the goal/path runs, or the watchdog stops the wheels
        calls["cmd_vel"] += 1
    if now >= next_goal:
        goal.publish(pose(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(-3, 3)))
        calls["goal"] += 1
        next_goal = now + 7
    if now >= next_path:
        p = Path()
        p.header.frame_id = "odom"
        p.poses = [pose(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), 0.0) for _ in range(rng.randint(1, 6))]
        path.publish(p)
        calls["path"] += 1
        next_path = now + 19
    if now >= next_srv:
        try:
            if rng.random() < 0.5:
                reset()
                calls["reset_odometry"] += 1
            else:
                estop(True)
                estop(False)
                calls["emergency_stop"] += 2
        except Exception:
            calls["failed"] += 1
        next_srv = now + 3
    tick += 0.05  # 20 Hz
    time.sleep(max(0.0, tick - time.monotonic()))
rss1 = rss_kb()
s = [x for x in stamps if t0 <= x <= end]
print(f"RSS of omni_driver: start {rss0} kB, end {rss1} kB ({rss1 - rss0:+d} kB)")
n_min = int(math.ceil(minutes))
for m in range(n_min):
    a, b = t0 + 60 * m, min(t0 + 60 * (m + 1), end)
    k = sum(1 for x in s if a <= x < b)
    print(f"  minute {m + 1}: odom {k / (b - a):.2f} Hz")
gaps = [b - a for a, b in zip(s, s[1:])]
print(f"odom: {len(s)} messages, mean {len(s) / (end - t0):.2f} Hz, worst gap {1000 * max(gaps):.1f} ms"
      if gaps else "odom: no messages")
print("sent:", ", ".join(f"{k} {v}" for k, v in calls.items()))
alive = True
try:
    open(f"/proc/{pid}/status").close()
except OSError:
    alive = False
print("omni_driver still running:", "yes" if alive else "NO")
rospy.signal_shutdown("done")
sys.exit(0 if alive and gaps else 1)
PY
