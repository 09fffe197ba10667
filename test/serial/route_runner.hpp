/// @file route_runner.hpp
/// @brief Test helper: drives a route through any omni::RobotIO with
///        omni_host::BaseController + omni::WaypointFollower, the way the
///        `omni run` command does (standstill calibration, then the route).
#pragma once

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "omni_core/waypoint_follower.hpp"
#include "omni_host/base_controller.hpp"
#include "omni_host/host_config.hpp"
#include "omni_io/robot_io.hpp"

namespace omni_serial_test {

inline std::string configDir() { return OMNI_SIM_DEFAULT_CONFIG_DIR; }

inline omni::host::HostConfig hostConfig() {
  return omni::host::loadHostConfig(configDir() + "/robot.yaml", configDir() + "/control.yaml");
}

/// The paper's square, X = {0,120,120,0,0}, Y = {0,0,-120,-120,0} cm, in the odom frame.
inline std::vector<omni::Waypoint> paperSquare() {
  std::vector<omni::Waypoint> w(4);
  w[0].x_m = 1.2;
  w[1].x_m = 1.2;
  w[1].y_m = -1.2;
  w[2].y_m = -1.2;
  return w;
}

struct RouteResult {
  bool done = false;
  double robot_time_s = 0.0;      ///< stamp of the last sample minus the first
  omni::Pose2 estimate{};         ///< final odometry estimate (odom frame)
  int samples = 0;
  int timeouts = 0;               ///< waitForSample time-outs (link outages)
  bool saw_fault = false;         ///< status().fault was seen during the run
  std::string fault_message;      ///< the first fault message seen
};

/// Runs calibration + route. `max_robot_time_s` bounds the run in robot time;
/// `max_wall_timeouts` bounds consecutive timeouts (the link is gone for good).
inline RouteResult runRoute(omni::RobotIO& io, const std::vector<omni::Waypoint>& route, double max_robot_time_s,
                            int max_wall_timeouts = 100) {
  const omni::host::HostConfig cfg = hostConfig();
  omni::host::BaseController base(cfg, io.info());
  base.reset(omni::Pose2{});
  omni::WaypointFollower<> follower(cfg.route);
  const double period = io.info().sample_period_s;
  RouteResult r;
  omni::SensorSample s;
  bool started = false;
  double t0 = -1.0;
  int consecutive_timeouts = 0;
  io.setWheelSpeeds({0, 0, 0, 0});
  while (true) {
    if (!io.waitForSample(s, 0.1)) {
      ++r.timeouts;
      const omni::LinkStatus st = io.status();
      if (st.fault && !r.saw_fault) {
        r.saw_fault = true;
        r.fault_message = st.message;
      }
      if (++consecutive_timeouts > max_wall_timeouts) break;
      continue;
    }
    consecutive_timeouts = 0;
    if (!r.saw_fault && io.status().fault) {
      r.saw_fault = true;
      r.fault_message = io.status().message;
    }
    const omni::host::BaseState& st = base.update(s);
    ++r.samples;
    if (t0 < 0) t0 = s.stamp_s;
    r.robot_time_s = s.stamp_s - t0;
    if (r.robot_time_s > max_robot_time_s) break;
    // After an outage the sample gap can be long: the route's clock advances
    // by one period, not by the gap (the robot was held still meanwhile).
    const double dt = std::clamp(st.dt_s, 0.0, 5.0 * period);
    if (!started) {
      io.setWheelSpeeds(base.stop());
      if (r.robot_time_s >= cfg.calibration_time_s) {
        follower.start(st.estimate.pose, route.data(), static_cast<int>(route.size()));
        started = true;
      }
      continue;
    }
    const omni::FollowerOutput out = follower.update(st.estimate.pose, dt);
    if (out.done) {
      r.done = true;
      io.setWheelSpeeds(base.stop());
      break;
    }
    io.setWheelSpeeds(base.command(out.command, dt));
  }
  r.estimate = base.state().estimate.pose;
  return r;
}

/// Lets the robot come to rest after a route (a few samples at zero).
inline void settle(omni::RobotIO& io, double seconds) {
  omni::SensorSample s;
  const int n = static_cast<int>(seconds / io.info().sample_period_s);
  for (int i = 0; i < n; ++i) {
    io.setWheelSpeeds({0, 0, 0, 0});
    if (!io.waitForSample(s, 0.5)) break;
  }
}

}  // namespace omni_serial_test
