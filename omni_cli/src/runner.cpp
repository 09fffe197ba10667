#include "omni_cli/runner.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "omni_cli/metrics.hpp"
#include "omni_core/angles.hpp"
#include "omni_host/drive_supervisor.hpp"
#include "omni_host/stop_signals.hpp"

namespace omni {
namespace cli {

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
  res.noise =
      opt.backend.kind == host::BackendKind::Sim ? opt.backend.noise : "n/a (not simulated here)";
  res.seed = opt.backend.seed;
  res.backend = host::toString(opt.backend.kind);
  res.estimator = opt.paper_estimator ? "paper" : "omni";
  res.waypoints = static_cast<int>(route.waypoints.size());
  res.target = finalTarget(route);

  host::Backend backend = host::openBackend(opt.backend);
  RobotIO& io = *backend.io;
  host::SimulationView* sim = backend.sim.get();
  res.has_truth = sim != nullptr;

  Placement place;
  if (sim != nullptr) {
    const host::SimArena a = sim->arena();
    place = placeRoute(route, a.half_x_m, a.half_y_m, sim->footprintRadiusM());
    sim->resetPose(Pose2{route.start.x_m + place.offset_x_m, route.start.y_m + place.offset_y_m,
                         route.start.yaw_rad});
  }
  auto truthInRoute = [&]() {
    const Pose2 w = sim->groundTruth().pose;
    return Pose2{w.x_m - place.offset_x_m, w.y_m - place.offset_y_m, w.yaw_rad};
  };

  // The drive loop: standstill calibration, then the route, then a hold of
  // settle_after_s on the last pose. No velocity commands, so no timeout.
  host::SupervisorConfig sc;
  sc.cmd_timeout_s = 0.0;
  sc.route_hold_s = opt.settle_after_s;
  sc.route_time_margin_s =
      kRunTimeMarginS;  // the budget checkRunTime capped when the file was read
  sc.drive_with_paper_estimator = opt.paper_estimator;
  host::DriveSupervisor sup(opt.host, io, sc, {}, route.start);

  auto next = [&]() -> const host::DriveStep& {
    if (!sup.step(2.0)) {
      sup.stopNow();
      throw std::runtime_error("omni: no sample from the '" +
                               std::string(host::toString(opt.backend.kind)) +
                               "' backend within 2 s: " + io.status().message);
    }
    return sup.lastStep();
  };

  while (sup.state() == host::DriveState::kCalibrating) {
    if ((res.stopped_by_signal = host::StopSignals::pending()) != 0) break;
    if (next().events.calibration_overdue) {
      sup.stopNow();
      throw std::runtime_error("omni: " + host::calibrationOverdueMessage(opt.host));
    }
  }
  const double t0 = sup.baseState().stamp_s;

  TrackStatistics stats(referencePolyline(route));
  if (res.stopped_by_signal == 0) {
    const host::CommandResult started =
        sup.startRoute(route.waypoints, route.start, followerConfigFor(route, opt.host.route));
    if (!started.accepted()) {
      sup.stopNow();
      throw std::runtime_error("omni: route " + route.file +
                               " not started: " + toString(started.status) + " " + started.detail);
    }
    if (res.has_truth) stats.add(truthInRoute());
  }

  RunRow row;
  bool recorded_any = false;
  // Rows go to the caller's sink as they come (streamed to the CSV), or are
  // kept in the result when there is none.
  auto record = [&](const RunRow& r) {
    recorded_any = true;
    if (opt.row_sink) {
      opt.row_sink(r);
    } else {
      res.rows.push_back(r);
    }
  };
  while (sup.state() == host::DriveState::kRoute) {
    if ((res.stopped_by_signal = host::StopSignals::pending()) != 0) break;
    const host::DriveStep& st = next();
    const Pose2 truth = res.has_truth ? truthInRoute() : st.driving_estimate;
    stats.add(truth);
    if (opt.record) {
      row.t_s = st.base->stamp_s - t0;
      if (st.route_active) row.reference = st.route.reference;
      row.truth = truth;
      row.estimate = st.driving_estimate;
      row.other_estimate = st.other_estimate;
      row.setpoint_rad_s = st.setpoints_rad_s;
      row.wheel_speed_rad_s = st.base->wheel_speed_rad_s;
      record(row);
    }
  }
  // A stopped program leaves the robot still: zero set points now (also
  // after a signal, which cancels the route).
  sup.stopNow();
  if (opt.record && recorded_any) {
    row.setpoint_rad_s = sup.lastSetpoints();  // the final stop is part of the record
    record(row);
  }

  const host::BaseState& st = sup.baseState();
  res.sim_time_s = st.stamp_s - t0;
  res.final_estimate = sup.drivingEstimate();
  const Pose2 other = opt.paper_estimator ? st.estimate.pose : st.paper_pose;
  res.final_truth = res.has_truth ? truthInRoute() : res.final_estimate;
  const host::RouteOutcome& outcome = sup.routeOutcome();
  res.waypoints_reached = outcome.waypoints_reached;
  res.reached = outcome.reached && res.stopped_by_signal == 0;
  res.final_position_error_m =
      std::hypot(res.final_truth.x_m - res.target.x_m, res.final_truth.y_m - res.target.y_m);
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
  res.link = io.status();
  res.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return res;
}

}  // namespace cli
}  // namespace omni
