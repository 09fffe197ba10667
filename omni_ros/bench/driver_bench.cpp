// omni_driver_bench: measures, next to a running omni_driver,
//  - the odom and tf (odom -> base_footprint) rates and inter-arrival gaps,
//  - the CPU time of the driver process (from /proc/<pid>/stat) as % of one core,
//  - cmd_vel -> wheel set point latency: cmd_vel is published at ~rate
//    alternating between two yaw rates (the robot spins in place); the driver
//    stamps ~wheel_setpoints right after the backend accepted the set points;
//    latency = stamp of the first changed set point after the send - send time
//    (same machine clock). Each command starts from a settled set point.
// Parameters: ~duration [s], ~warmup [s], ~rate [Hz], ~driver_pid, ~setpoint_topic.
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace {

double cpuSeconds(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(f, line)) return -1.0;
  // Fields after the ")" of the command name: state is field 3; utime 14, stime 15.
  const auto close = line.rfind(')');
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(
      v.size() - 1,
      static_cast<std::size_t>(std::lround(p / 100.0 * static_cast<double>(v.size() - 1))));
  return v[i];
}

std::mutex mu;
bool measuring = false;
std::vector<double> odom_gaps, latencies, odom_age;
ros::WallTime last_odom;
long odom_count = 0, tf_count = 0;
std::string base_frame = "base_footprint";
// latency state
bool pending = false;
ros::Time sent_at;
std::vector<double> reference, latest;

void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
  std::lock_guard<std::mutex> l(mu);
  const ros::WallTime now = ros::WallTime::now();
  if (measuring) {
    ++odom_count;
    if (!last_odom.isZero()) odom_gaps.push_back((now - last_odom).toSec());
    odom_age.push_back(ros::Time::now().toSec() - m->header.stamp.toSec());
  }
  last_odom = now;
}

void onTf(const tf2_msgs::TFMessage::ConstPtr& m) {
  std::lock_guard<std::mutex> l(mu);
  if (!measuring) return;
  for (const auto& t : m->transforms) {
    if (t.child_frame_id == base_frame) ++tf_count;
  }
}

void onSetpoint(const sensor_msgs::JointState::ConstPtr& m) {
  std::lock_guard<std::mutex> l(mu);
  if (pending && m->header.stamp >= sent_at && m->velocity != reference) {
    if (measuring) latencies.push_back((m->header.stamp - sent_at).toSec());
    pending = false;
  }
  latest = m->velocity;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "omni_driver_bench");
  ros::NodeHandle nh, pnh("~");
  double duration = 60.0, warmup = 4.0, rate = 10.0;
  int pid = 0;
  std::string setpoint_topic = "omni_driver/wheel_setpoints";
  pnh.param("duration", duration, duration);
  pnh.param("warmup", warmup, warmup);
  pnh.param("rate", rate, rate);
  pnh.param("driver_pid", pid, pid);
  pnh.param("setpoint_topic", setpoint_topic, setpoint_topic);
  pnh.param("base_frame", base_frame, base_frame);
  const auto nodelay = ros::TransportHints().tcpNoDelay();
  auto odom_sub = nh.subscribe("odom", 100, onOdom, nodelay);
  auto tf_sub = nh.subscribe("/tf", 100, onTf, nodelay);
  auto sp_sub = nh.subscribe(setpoint_topic, 100, onSetpoint, nodelay);
  auto pub = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  ros::AsyncSpinner spinner(2);
  spinner.start();

  // Wait for the driver and its gyro calibration.
  while (ros::ok() && (pub.getNumSubscribers() == 0 || sp_sub.getNumPublishers() == 0))
    ros::WallDuration(0.05).sleep();
  ros::WallDuration(warmup).sleep();

  const ros::WallTime t_start = ros::WallTime::now();
  const double cpu_start = pid > 0 ? cpuSeconds(pid) : -1.0;
  {
    std::lock_guard<std::mutex> l(mu);
    measuring = true;
  }
  geometry_msgs::Twist cmd;
  long sent = 0;
  ros::WallRate r(rate);
  while (ros::ok() && (ros::WallTime::now() - t_start).toSec() < duration) {
    cmd.angular.z = (sent % 2 == 0) ? 0.3 : 0.2;
    {
      std::lock_guard<std::mutex> l(mu);
      reference = latest;
      pending = true;
      sent_at = ros::Time::now();
    }
    pub.publish(cmd);
    ++sent;
    r.sleep();
  }
  const double wall = (ros::WallTime::now() - t_start).toSec();
  const double cpu_end = pid > 0 ? cpuSeconds(pid) : -1.0;
  {
    std::lock_guard<std::mutex> l(mu);
    measuring = false;
  }
  cmd.angular.z = 0.0;
  pub.publish(cmd);
  ros::WallDuration(0.3).sleep();

  std::lock_guard<std::mutex> l(mu);
  std::printf("omni_driver_bench: %.1f s window\n", wall);
  std::printf(
      "  odom: %.2f Hz (%ld msgs), gap p50 %.2f ms, p99 %.2f ms, max %.2f ms; stamp age p99 %.2f "
      "ms\n",
      odom_count / wall, odom_count, 1e3 * percentile(odom_gaps, 50),
      1e3 * percentile(odom_gaps, 99), 1e3 * percentile(odom_gaps, 100),
      1e3 * percentile(odom_age, 99));
  std::printf("  tf odom->%s: %.2f Hz\n", base_frame.c_str(), tf_count / wall);
  if (pid > 0)
    std::printf("  driver CPU: %.1f %% of one core\n", 100.0 * (cpu_end - cpu_start) / wall);
  std::printf(
      "  cmd_vel -> set point latency: %zu of %ld commands matched, p50 %.3f ms, p99 %.3f ms, max "
      "%.3f ms\n",
      latencies.size(), sent, 1e3 * percentile(latencies, 50), 1e3 * percentile(latencies, 99),
      1e3 * percentile(latencies, 100));
  return 0;
}
