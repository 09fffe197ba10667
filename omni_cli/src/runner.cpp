#include "omni_cli/runner.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "omni_cli/metrics.hpp"
#include "omni_core/angles.hpp"
#include "omni_core/waypoint_follower.hpp"
#include "omni_host/base_controller.hpp"
#include "omni_sim/sim_robot.hpp"

namespace omni {
namespace cli {

double footprintRadiusM(const sim::SimConfig& c) {
  const double hx = 0.5 * c.chassis.length_m;
  const double hy = 0.5 * c.chassis.width_m;
  const double cut = c.chassis.corner_cut_m;
  return std::max(std::hypot(hx, hy - cut), std::hypot(hx - cut, hy));
}

namespace {

Pose2 finalTarget(const Route& route) {
  const std::vector<Pose2> pts = referencePolyline(route);
  return pts.back();
}

}  // namespace

RunResult runRoute(const Route& route, const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  RunResult res;
  res.file = route.file;
  res.name = route.name;
  res.mode = route.mode_name;
  res.noise = opt.backend.kind == "sim" ? opt.backend.noise : "n/a (not simulated here)";
  res.seed = opt.backend.seed;
  res.backend = opt.backend.kind;
  res.estimator = opt.paper_estimator ? "paper" : "omni";
  res.waypoints = static_cast<int>(route.waypoints.size());
  res.target = finalTarget(route);

  sim::SimRobot* sim = nullptr;
  std::unique_ptr<RobotIO> io = host::openBackend(opt.backend, &sim);
  res.has_truth = sim != nullptr;

  Placement place;
  if (sim != nullptr) {
    const sim::ArenaBounds a = sim->arena();
    place = placeRoute(route, a.half_x_m, a.half_y_m, footprintRadiusM(sim->config()));
    sim->resetPose(Pose2{route.start.x_m + place.offset_x_m, route.start.y_m + place.offset_y_m,
                         route.start.yaw_rad});
  }
  auto truthInRoute = [&]() {
    const Pose2 w = sim->groundTruth().pose;
    return Pose2{w.x_m - place.offset_x_m, w.y_m - place.offset_y_m, w.yaw_rad};
  };

  host::BaseController base(opt.host, io->info());
  base.reset(route.start);

  const WaypointFollowerConfig fc = followerConfigFor(route, opt.host.route);
  WaypointFollower<64> follower(fc);

  const double period = io->info().sample_period_s;
  SensorSample sample;
  auto next = [&](bool held_still) -> const host::BaseState& {
    if (!io->waitForSample(sample, 2.0)) {
      io->setWheelSpeeds({0.0, 0.0, 0.0, 0.0});
      throw std::runtime_error("omni: no sample from the '" + opt.backend.kind +
                               "' backend within 2 s: " + io->status().message);
    }
    return base.update(sample, held_still);
  };

  // Standstill calibration: the estimator learns the gyro bias.
  const int calib_steps = static_cast<int>(std::ceil(opt.host.calibration_time_s / period));
  for (int i = 0; i < calib_steps; ++i) {
    io->setWheelSpeeds({0.0, 0.0, 0.0, 0.0});
    next(true);
  }
  if (calib_steps > 0 && opt.host.estimator.gyro_weight > 0.0 && !base.gyroBiasValid()) {
    throw std::runtime_error("omni: the gyro bias is not known after " +
                             std::to_string(opt.host.calibration_time_s) +
                             " s of standstill (estimator.calibration_time_s in " +
                             opt.host.control_file + " must exceed gyro_bias_tau_s + gyro_bias_settle_s)");
  }
  const double t0 = base.state().stamp_s;

  follower.start(route.start, route.waypoints.data(), static_cast<int>(route.waypoints.size()));
  const double budget_s =
      runTimeBudgetS(follower.plannedDurationS(), follower.numPrimitives(), fc.settle_timeout_s);
  TrackStatistics stats(referencePolyline(route));
  if (res.has_truth) stats.add(truthInRoute());

  double hold_left_s = opt.settle_after_s;
  while (true) {
    const host::BaseState& st = next(false);
    const double dt = st.dt_s > 0.0 ? st.dt_s : period;
    const Pose2 est = opt.paper_estimator ? st.paper_pose : st.estimate.pose;
    const Pose2 other = opt.paper_estimator ? st.estimate.pose : st.paper_pose;
    const FollowerOutput out = follower.update(est, dt);
    const std::array<double, kNumWheels> w = base.command(out.command, dt);
    io->setWheelSpeeds(w);

    const Pose2 truth = res.has_truth ? truthInRoute() : est;
    stats.add(truth);
    if (opt.record) {
      RunRow row;
      row.t_s = st.stamp_s - t0;
      row.reference = out.reference;
      row.truth = truth;
      row.estimate = est;
      row.other_estimate = other;
      row.setpoint_rad_s = w;
      row.wheel_speed_rad_s = st.wheel_speed_rad_s;
      if (opt.row_sink) {
        opt.row_sink(row);
      } else {
        res.rows.push_back(row);
      }
    }
    if (out.done) {
      hold_left_s -= dt;
      if (hold_left_s <= 0.0) break;
    }
    if (st.stamp_s - t0 > budget_s) break;  // follower gave up on a waypoint long ago
  }
  io->setWheelSpeeds({0.0, 0.0, 0.0, 0.0});

  const host::BaseState& st = base.state();
  res.sim_time_s = st.stamp_s - t0;
  res.final_estimate = opt.paper_estimator ? st.paper_pose : st.estimate.pose;
  const Pose2 other = opt.paper_estimator ? st.estimate.pose : st.paper_pose;
  res.final_truth = res.has_truth ? truthInRoute() : res.final_estimate;
  for (int i = 0; i < res.waypoints; ++i) res.waypoints_reached += follower.reached(i) ? 1 : 0;
  res.reached = follower.allReached();
  res.final_position_error_m = std::hypot(res.final_truth.x_m - res.target.x_m,
                                          res.final_truth.y_m - res.target.y_m);
  res.final_heading_error_deg =
      std::abs(radToDeg(angleDifference(res.final_truth.yaw_rad, res.target.yaw_rad)));
  res.max_cross_track_error_m = stats.maxM();
  res.rms_cross_track_error_m = stats.rmsM();
  res.max_abs_error_x_m = stats.maxAbsXM();
  res.max_abs_error_y_m = stats.maxAbsYM();
  res.distance_travelled_m = stats.distanceTravelledM();
  res.odometry_drift_m = std::hypot(res.final_estimate.x_m - res.final_truth.x_m,
                                    res.final_estimate.y_m - res.final_truth.y_m);
  res.odometry_drift_heading_deg =
      std::abs(radToDeg(angleDifference(res.final_estimate.yaw_rad, res.final_truth.yaw_rad)));
  res.other_odometry_drift_m =
      std::hypot(other.x_m - res.final_truth.x_m, other.y_m - res.final_truth.y_m);
  res.link = io->status();
  res.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return res;
}

}  // namespace cli
}  // namespace omni
