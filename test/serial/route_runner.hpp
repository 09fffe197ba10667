/// @file route_runner.hpp
/// @brief Test helper: drives a route through any omni::RobotIO with
///        omni_host::DriveSupervisor, the drive loop of the `omni run`
///        command (standstill calibration, then the route).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "omni_core/waypoint_follower.hpp"
#include "omni_host/drive_supervisor.hpp"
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
  double robot_time_s = 0.0;  ///< stamp of the last sample minus the first
  omni::Pose2 estimate{};     ///< final odometry estimate (odom frame)
  int samples = 0;
  int timeouts = 0;           ///< waitForSample time-outs (link outages)
  bool saw_fault = false;     ///< status().fault was seen during the run
  std::string fault_message;  ///< the first fault message seen
};

/// Runs calibration + route through omni_host::DriveSupervisor (the drive
/// loop of `omni run` and the driver) on the robot's sample clock.
/// `max_robot_time_s` bounds the run in robot time; `max_wall_timeouts`
/// bounds consecutive timeouts (the link is gone for good).
inline RouteResult runRoute(omni::RobotIO& io, const std::vector<omni::Waypoint>& route,
                            double max_robot_time_s, int max_wall_timeouts = 100) {
  const omni::host::HostConfig cfg = hostConfig();
  omni::host::DriveSupervisor sup(cfg, io);
  RouteResult r;
  bool started = false;
  double t0 = -1.0;
  int consecutive_timeouts = 0;
  auto noteFault = [&] {
    const omni::LinkStatus st = io.status();
    if (st.fault && !r.saw_fault) {
      r.saw_fault = true;
      r.fault_message = st.message;
    }
  };
  io.setWheelSpeeds({0, 0, 0, 0});
  while (true) {
    if (!sup.step(0.1)) {
      ++r.timeouts;
      noteFault();
      if (++consecutive_timeouts > max_wall_timeouts) break;
      continue;
    }
    consecutive_timeouts = 0;
    noteFault();
    ++r.samples;
    const double stamp = sup.baseState().stamp_s;
    if (t0 < 0) t0 = stamp;
    r.robot_time_s = stamp - t0;
    if (r.robot_time_s > max_robot_time_s) break;
    if (!started && sup.state() == omni::host::DriveState::kIdle) {
      started = sup.startRoute(route).accepted();
    } else if (started && sup.state() != omni::host::DriveState::kRoute) {
      r.done = sup.routeOutcome().finished;
      break;
    }
  }
  sup.stopNow();
  r.estimate = sup.baseState().estimate.pose;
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
