// Helpers for the omni_driver rostests: recorders with a mutex, waiting with
// generous timeouts (the machine may be loaded), cmd_vel streaming.
#pragma once

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <cmath>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace omni_test {

struct OdomSample {
  ros::WallTime received;
  nav_msgs::Odometry msg;
};

/// Records every message of one Odometry topic.
class OdomRecorder {
 public:
  OdomRecorder(ros::NodeHandle& nh, const std::string& topic)
      : sub_(nh.subscribe(topic, 200, &OdomRecorder::cb, this,
                          ros::TransportHints().tcpNoDelay())) {}

  /// Samples received since wall time t.
  std::vector<OdomSample> since(const ros::WallTime& t) const {
    std::lock_guard<std::mutex> l(mu_);
    std::vector<OdomSample> out;
    for (const auto& s : samples_) {
      if (s.received >= t) out.push_back(s);
    }
    return out;
  }
  /// Samples whose header stamp (the driver's clock) lies in [from, to]: a
  /// delivery delay in this process does not move a sample into the wrong window.
  std::vector<OdomSample> stamped(const ros::Time& from, const ros::Time& to) const {
    std::lock_guard<std::mutex> l(mu_);
    std::vector<OdomSample> out;
    for (const auto& s : samples_) {
      if (s.msg.header.stamp >= from && s.msg.header.stamp <= to) out.push_back(s);
    }
    return out;
  }
  bool last(nav_msgs::Odometry& out) const {
    std::lock_guard<std::mutex> l(mu_);
    if (samples_.empty()) return false;
    out = samples_.back().msg;
    return true;
  }
  std::size_t count() const {
    std::lock_guard<std::mutex> l(mu_);
    return samples_.size();
  }

 private:
  void cb(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    samples_.push_back({ros::WallTime::now(), *m});
    if (samples_.size() > 20000) samples_.erase(samples_.begin(), samples_.begin() + 10000);
  }
  mutable std::mutex mu_;
  std::vector<OdomSample> samples_;
  ros::Subscriber sub_;
};

/// Mean body twist over samples (vx, vy, wz).
inline void meanTwist(const std::vector<OdomSample>& s, double& vx, double& vy, double& wz) {
  vx = vy = wz = 0.0;
  if (s.empty()) return;
  for (const auto& o : s) {
    vx += o.msg.twist.twist.linear.x;
    vy += o.msg.twist.twist.linear.y;
    wz += o.msg.twist.twist.angular.z;
  }
  vx /= s.size();
  vy /= s.size();
  wz /= s.size();
}

inline double yawOf(const nav_msgs::Odometry& m) {
  const auto& q = m.pose.pose.orientation;
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

/// Polls `pred` (wall clock) until true or timeout.
inline bool waitFor(const std::function<bool()>& pred, double timeout_s, double poll_s = 0.01) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (pred()) return true;
    ros::WallDuration(poll_s).sleep();
  }
  return pred();
}

/// Streams `twist` on `pub` at `rate_hz` for `duration_s` (wall clock).
inline void drive(ros::Publisher& pub, double vx, double vy, double wz, double duration_s,
                  double rate_hz = 50.0) {
  geometry_msgs::Twist t;
  t.linear.x = vx;
  t.linear.y = vy;
  t.angular.z = wz;
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(duration_s);
  ros::WallRate r(rate_hz);
  while (ros::ok() && ros::WallTime::now() < end) {
    pub.publish(t);
    r.sleep();
  }
}

inline void waitForSubscribers(ros::Publisher& pub, double timeout_s = 30.0) {
  waitFor([&] { return pub.getNumSubscribers() > 0; }, timeout_s);
}

}  // namespace omni_test
