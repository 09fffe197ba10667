#include "omni_ros/omni_driver.hpp"

#include <rosgraph_msgs/Clock.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "omni_core/angles.hpp"
#include "omni_host/backend.hpp"
#include "omni_calibration/calibration.hpp"
#include "omni_ros/reconfigure.hpp"

namespace omni {
namespace ros_driver {

namespace {

double seconds(OmniDriver::Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string orDefault(const std::string& path, const char* file) {
  return path.empty() ? host::defaultConfigDir() + "/" + file : path;
}

void warnUnknownParameters(const ros::NodeHandle& pnh) {
  std::vector<std::string> names;
  if (!ros::param::getParamNames(names)) return;
  const std::string prefix = pnh.getNamespace() + "/";
  const auto known = knownParameterNames();
  for (const auto& n : names) {
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rel = n.substr(prefix.size());
    if (std::find(known.begin(), known.end(), rel) == known.end()) {
      ROS_WARN("omni_driver: unknown parameter '%s' is ignored (misspelt?)", n.c_str());
    }
  }
}

/// The simulator is not thread-safe: this RobotIO serialises its calls, so
/// the loop can step it (waitForSample, ~0.1 ms unpaced) outside the
/// driver's mutex while a callback sends set points.
class LockedRobotIO final : public RobotIO {
 public:
  explicit LockedRobotIO(RobotIO& io) : io_(io) {}
  const RobotInfo& info() const override { return io_.info(); }
  void setWheelSpeeds(const std::array<double, kNumWheels>& w) override {
    std::lock_guard<std::mutex> l(m_);
    io_.setWheelSpeeds(w);
  }
  bool waitForSample(SensorSample& out, double timeout_s) override {
    std::lock_guard<std::mutex> l(m_);
    return io_.waitForSample(out, timeout_s);
  }
  LinkStatus status() const override {
    std::lock_guard<std::mutex> l(m_);
    return io_.status();
  }

 private:
  RobotIO& io_;
  mutable std::mutex m_;
};

/// Forwards to a RobotIO that is thread-safe itself (the serial backend).
class ForwardRobotIO final : public RobotIO {
 public:
  explicit ForwardRobotIO(RobotIO& io) : io_(io) {}
  const RobotInfo& info() const override { return io_.info(); }
  void setWheelSpeeds(const std::array<double, kNumWheels>& w) override { io_.setWheelSpeeds(w); }
  bool waitForSample(SensorSample& out, double timeout_s) override {
    return io_.waitForSample(out, timeout_s);
  }
  LinkStatus status() const override { return io_.status(); }

 private:
  RobotIO& io_;
};

}  // namespace

OmniDriver::OmniDriver(const ros::NodeHandle& nh, const ros::NodeHandle& pnh)
    : nh_(nh), pnh_(pnh), params_(readDriverParams(pnh)), updater_(nh, pnh) {
  warnUnknownParameters(pnh_);
  const std::string robot_yaml = orDefault(params_.robot_config, "robot.yaml");
  const std::string control_yaml = orDefault(params_.control_config, "control.yaml");
  config_ = host::loadHostConfig(robot_yaml, control_yaml);
  try {
    host::applyCalibrationFile(params_.calibration_file, config_);
  } catch (const std::runtime_error& e) {
    throw ParameterError("parameter '~calibration_file' = '" + params_.calibration_file +
                         "': " + e.what());
  }
  if (!params_.calibration_file.empty())
    ROS_INFO("omni_driver: calibration %s applied", params_.calibration_file.c_str());

  host::BackendOptions options;
  options.kind = params_.backend;
  options.robot_yaml = robot_yaml;
  options.noise = params_.sim_noise;
  options.seed = static_cast<std::uint64_t>(params_.sim_seed);
  // The driver paces the simulator itself (run(): it sleeps on a fixed grid
  // outside its mutex, then steps one sample period); the simulator's own
  // pacing would sleep inside waitForSample, i.e. inside the lock below.
  options.realtime = false;
  options.port = params_.serial_port;
  options.baud = params_.serial_baud;
  backend_ = host::openBackend(options);
  const Pose2 initial{params_.sim_initial_pose[0], params_.sim_initial_pose[1],
                      params_.sim_initial_pose[2]};
  if (backend_.sim) {
    const host::SimArena a = backend_.sim->arena();
    if (std::abs(initial.x_m) > a.half_x_m || std::abs(initial.y_m) > a.half_y_m) {
      throw ParameterError(
          "parameter '~sim/initial_pose' = [" + std::to_string(initial.x_m) + ", " +
          std::to_string(initial.y_m) + ", " + std::to_string(initial.yaw_rad) +
          "]: the position must lie inside the arena, x in [" + std::to_string(-a.half_x_m) + ", " +
          std::to_string(a.half_x_m) + "], y in [" + std::to_string(-a.half_y_m) + ", " +
          std::to_string(a.half_y_m) + "]");
    }
    backend_.sim->setPacing(false);
    backend_.sim->resetPose(initial);
    io_ = std::make_unique<LockedRobotIO>(*backend_.io);
    pace_on_wall_grid_ = true;
  } else {
    io_ = std::make_unique<ForwardRobotIO>(*backend_.io);
  }
  period_s_ = io_->info().sample_period_s;
  // Launch-file overrides (~max_vx_m_s, ...) of control.yaml's limits and
  // driver.yaml's values; later changed through dynamic_reconfigure.
  runtime_ = initialRuntimeParams(params_, config_.limits);
  readRuntimeOverrides(pnh_, runtime_);
  config_.limits = runtime_.limits;
  published_ = runtime_;
  // The supervisor's clock: the wall clock (steady), so the command timeout
  // and the limiter's dt are real time for a ROS user.
  epoch_ = Clock::now();
  const Clock::time_point epoch = epoch_;
  host::SupervisorConfig sup_cfg;
  sup_cfg.cmd_timeout_s = runtime_.cmd_vel_timeout_s;
  sup_ = std::make_unique<host::DriveSupervisor>(config_, *io_, sup_cfg,
                                                 [epoch] { return seconds(Clock::now() - epoch); });
  applyRuntimeLocked(runtime_);  // no other thread yet
  sup_->setSetpointObserver(
      [this](const std::array<double, kNumWheels>& w) { publishSetpoints(w); });

  pose_cov_ = diagonalCovariance(published_.pose_covariance_diagonal);
  twist_cov_ = diagonalCovariance(published_.twist_covariance_diagonal);
  imu_noise_ =
      ImuNoise{params_.imu_orientation_stddev_rad, params_.imu_angular_velocity_stddev_rad_s,
               params_.imu_linear_acceleration_stddev_m_s2, params_.imu_magnetic_field_stddev_t};
  joint_msg_ = makeJointState();
  setpoint_msg_.name.assign(jointNames().begin(), jointNames().begin() + kNumWheels);
  setpoint_msg_.velocity.assign(kNumWheels, 0.0);

  // Publishers (relative names: the node can be pushed into a namespace).
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
  imu_pub_ = nh_.advertise<sensor_msgs::Imu>("imu/data", 10);
  imu_raw_pub_ = nh_.advertise<sensor_msgs::Imu>("imu/data_raw", 10);
  mag_pub_ = nh_.advertise<sensor_msgs::MagneticField>("imu/mag", 10);
  joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("waypoint_markers", 1, true);
  setpoints_pub_ = pnh_.advertise<sensor_msgs::JointState>("wheel_setpoints", 10);
  if (backend_.sim) {  // simulation only: truth, the arena, world -> odom, /clock
    ground_truth_pub_ = nh_.advertise<nav_msgs::Odometry>("ground_truth/odom", 10);
    arena_pub_ = nh_.advertise<visualization_msgs::Marker>("arena", 1, true);
    if (params_.sim_publish_clock) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    static_tf_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
    publishWorldToOdom(initial);
    const host::SimArena a = backend_.sim->arena();
    arena_pub_.publish(arenaMarker(a.half_x_m, a.half_y_m, params_.world_frame));
  }
  markers_pub_.publish(waypointMarkers(Pose2{}, {}, params_.odom_frame));

  const auto nodelay = ros::TransportHints().tcpNoDelay();
  cmd_vel_sub_ = nh_.subscribe("cmd_vel", 1, &OmniDriver::onCmdVel, this, nodelay);
  // With move_base running, move_base_simple/goal is move_base's: ~accept_goals false.
  if (params_.accept_goals)
    goal_sub_ = nh_.subscribe("move_base_simple/goal", 1, &OmniDriver::onGoal, this, nodelay);
  path_sub_ = nh_.subscribe("waypoints", 1, &OmniDriver::onPath, this, nodelay);
  initialpose_sub_ = nh_.subscribe("initialpose", 1, &OmniDriver::onInitialPose, this);
  reset_srv_ = pnh_.advertiseService("reset_odometry", &OmniDriver::onResetOdometry, this);
  estop_srv_ = pnh_.advertiseService("emergency_stop", &OmniDriver::onEmergencyStop, this);
  set_pose_srv_ = pnh_.advertiseService("set_pose", &OmniDriver::onSetPose, this);
  // dynamic_reconfigure's interface (the names dynparam and its Python client use).
  reconfigure_descriptions_pub_ =
      pnh_.advertise<dynamic_reconfigure::ConfigDescription>("parameter_descriptions", 1, true);
  reconfigure_updates_pub_ =
      pnh_.advertise<dynamic_reconfigure::Config>("parameter_updates", 1, true);
  reconfigure_descriptions_pub_.publish(reconfigureDescription(runtime_));
  reconfigure_updates_pub_.publish(toConfigMessage(runtime_));
  reconfigure_srv_ = pnh_.advertiseService("set_parameters", &OmniDriver::onReconfigure, this);

  updater_.setHardwareID(params_.backend == "sim" ? "omni_sim" : params_.serial_port);
  updater_.add("backend link", this, &OmniDriver::diagLink);
  updater_.add("sample loop", this, &OmniDriver::diagLoop);
  updater_.add("command", this, &OmniDriver::diagCommand);
  updater_.add("imu", this, &OmniDriver::diagImu);
  updater_.add("motors", this, &OmniDriver::diagMotors);

  ROS_INFO(
      "omni_driver: backend %s, %.0f Hz samples, odom '%s' -> '%s' (tf %s), cmd_vel timeout %.3f "
      "s, "
      "gyro calibration %.1f s",
      params_.backend.c_str(), 1.0 / period_s_, params_.odom_frame.c_str(),
      params_.base_frame.c_str(), runtime_.publish_tf ? "on" : "off", runtime_.cmd_vel_timeout_s,
      config_.calibration_time_s);
  if (!params_.accept_goals)
    ROS_INFO("omni_driver: ~accept_goals false: move_base_simple/goal is not subscribed");
}

OmniDriver::~OmniDriver() {
  if (sup_) {
    std::lock_guard<std::mutex> lock(mutex_);
    sup_->stopNow();
  }
}

void OmniDriver::publishWorldToOdom(const Pose2& world_pose_of_odom) {
  geometry_msgs::TransformStamped t;
  fillTransform(world_pose_of_odom, params_.world_frame, params_.odom_frame, t);
  t.header.stamp = ros::Time::now();
  static_tf_->sendTransform(t);
}

void OmniDriver::applyRuntimeLocked(const RuntimeParams& r) {
  sup_->setLimits(r.limits);
  sup_->setCommandTimeout(r.cmd_vel_timeout_s);
  // 0 on an axis: that axis's acceleration limit (the supervisor's default).
  host::Deceleration d = host::decelerationOf(r.limits);
  if (r.watchdog_ax_m_s2 > 0.0) d.ax_m_s2 = r.watchdog_ax_m_s2;
  if (r.watchdog_ay_m_s2 > 0.0) d.ay_m_s2 = r.watchdog_ay_m_s2;
  if (r.watchdog_alpha_rad_s2 > 0.0) d.alpha_rad_s2 = r.watchdog_alpha_rad_s2;
  sup_->setWatchdogDeceleration(d);
}

// Called by the supervisor for every set point sent (under mutex_).
void OmniDriver::publishSetpoints(const std::array<double, kNumWheels>& wheels) {
  if (setpoints_pub_.getNumSubscribers() == 0) return;
  setpoint_msg_.header.stamp = ros::Time::now();
  for (int i = 0; i < kNumWheels; ++i) setpoint_msg_.velocity[i] = wheels[i];
  setpoints_pub_.publish(setpoint_msg_);
}

// --------------------------------------------------------------------------
// Callbacks (spinner thread)

void OmniDriver::onCmdVel(const geometry_msgs::Twist::ConstPtr& msg) {
  Twist2 twist;
  if (!toTwist2(*msg, twist)) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++rejected_commands_;
    ROS_WARN_THROTTLE(1.0, "omni_driver: cmd_vel with a non-finite field rejected (%llu so far)",
                      static_cast<unsigned long long>(rejected_commands_));
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const bool was_route = sup_->routeActive();
  const host::CommandResult r =
      sup_->velocity(twist);  // set points out now, not at the next sample
  if (!r.accepted()) {
    if (r.status == host::CommandStatus::kCalibrating) {
      ROS_WARN_THROTTLE(
          1.0, "omni_driver: learning the gyro bias at standstill (%.1f s left); cmd_vel ignored",
          sup_->calibrationRemainingS());
    } else {
      ROS_WARN_THROTTLE(2.0, "omni_driver: cmd_vel ignored: %s", host::toString(r.status));
    }
    return;
  }
  if (was_route) {
    ROS_INFO("omni_driver: route cancelled (cmd_vel received)");
    markers_dirty_ = true;
  }
  if (watchdog_tripped_) {
    ROS_INFO("omni_driver: cmd_vel resumed");
    watchdog_tripped_ = false;
  }
}

void OmniDriver::onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  Waypoint w;
  std::string error;
  if (!goalToWaypoint(*msg, params_.odom_frame, w, error)) {
    ROS_WARN("omni_driver: goal rejected: %s", error.c_str());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  startRouteLocked({w}, "goal");
}

void OmniDriver::onPath(const nav_msgs::Path::ConstPtr& msg) {
  std::vector<Waypoint> wps;
  std::string error;
  if (!pathToWaypoints(*msg, params_.odom_frame, kMaxWaypoints, wps, error)) {
    ROS_WARN("omni_driver: waypoints rejected: %s", error.c_str());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (wps.empty()) {
    if (sup_->cancelRoute()) {
      ROS_INFO("omni_driver: route cancelled (empty waypoint list received)");
      markers_dirty_ = true;
    }
    return;
  }
  startRouteLocked(wps, "waypoint route");
}

void OmniDriver::startRouteLocked(const std::vector<Waypoint>& waypoints, const char* what) {
  const std::vector<Waypoint>& wps = waypoints;
  std::string error;
  if (!checkReach(wps, sup_->drivingEstimate(), params_.max_goal_distance_m, error)) {
    ROS_WARN("omni_driver: %s rejected: %s", what, error.c_str());
    return;
  }
  const host::CommandResult r = sup_->startRoute(wps);
  if (!r.accepted()) {
    ROS_WARN("omni_driver: %s ignored: %s%s%s", what, host::toString(r.status),
             r.detail.empty() ? "" : ": ", r.detail.c_str());
    return;
  }
  markers_dirty_ = true;
  ROS_INFO("omni_driver: %s started: %zu waypoint(s), last (%.3f, %.3f), planned %.1f s", what,
           wps.size(), wps.back().x_m, wps.back().y_m, sup_->follower()->plannedDurationS());
}

// Service calls may come in bursts (scripts, a soak test): one log line per
// second at most, with the running count.
void OmniDriver::setPoseLocked(const Pose2& pose, const char* why) {
  if (sup_->routeActive()) markers_dirty_ = true;
  sup_->resetOdometry(pose);   // cancels a route
  odom_reset_pending_ = true;  // the loop re-anchors world -> odom (simulation)
  ++service_calls_;
  ROS_INFO_THROTTLE(
      1.0, "omni_driver: %s: odometry at (%.3f, %.3f, %.1f deg) in '%s' (%llu pose calls so far)",
      why, pose.x_m, pose.y_m, pose.yaw_rad * 180.0 / kPi, params_.odom_frame.c_str(),
      static_cast<unsigned long long>(service_calls_));
}
bool OmniDriver::onResetOdometry(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  std::lock_guard<std::mutex> lock(mutex_);
  setPoseLocked(Pose2{}, "odometry reset");
  return true;
}

bool OmniDriver::onSetPose(omni_robot::SetPose::Request& req, omni_robot::SetPose::Response& res) {
  Pose2 pose;
  std::string error;
  if (!toPose2(req.x, req.y, req.yaw, pose, error)) {
    res.success = false;
    res.message = "refused: " + error;
    ROS_WARN_THROTTLE(1.0, "omni_driver: ~set_pose %s", res.message.c_str());
    return true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  setPoseLocked(pose, "~set_pose");
  res.success = true;
  res.message = "odometry pose set";
  return true;
}

void OmniDriver::onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
  Pose2 pose;
  std::string error;
  if (!initialPoseToPose2(*msg, params_.odom_frame, pose, error)) {
    ROS_WARN_THROTTLE(1.0, "omni_driver: initialpose rejected: %s", error.c_str());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  setPoseLocked(pose, "initialpose");
}

bool OmniDriver::onReconfigure(dynamic_reconfigure::Reconfigure::Request& req,
                               dynamic_reconfigure::Reconfigure::Response& res) {
  RuntimeParams next;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      next = applyReconfigure(runtime_, req.config);
    } catch (const ParameterError& e) {
      // roscpp returns the exception's text to the caller as the service
      // error; the log says it too (dynparam prints only "couldn't set").
      ROS_WARN("omni_driver: dynamic_reconfigure refused: %s", e.what());
      throw;
    }
    applyRuntimeLocked(next);  // the ranges above are inside the supervisor's own
    runtime_ = next;
    runtime_dirty_ = true;
  }
  res.config = toConfigMessage(next);
  reconfigure_updates_pub_.publish(res.config);
  for (const RuntimeRange& r : runtimeRanges()) pnh_.setParam(r.name, *runtimeField(next, r.name));
  pnh_.setParam("publish_tf", next.publish_tf);
  ROS_INFO_THROTTLE(
      1.0,
      "omni_driver: reconfigured: max v (%.3g, %.3g) m/s, %.3g rad/s; max a (%.3g, %.3g) m/s^2, "
      "%.3g rad/s^2; cmd_vel timeout %.3g s; tf %s",
      next.limits.max_vx_m_s, next.limits.max_vy_m_s, next.limits.max_wz_rad_s,
      next.limits.max_ax_m_s2, next.limits.max_ay_m_s2, next.limits.max_alpha_rad_s2,
      next.cmd_vel_timeout_s, next.publish_tf ? "on" : "off");
  return true;
}

bool OmniDriver::onEmergencyStop(std_srvs::SetBool::Request& req,
                                 std_srvs::SetBool::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool was = sup_->emergencyStop();
  if (req.data && !was) {
    if (sup_->routeActive()) markers_dirty_ = true;
    sup_->setEmergencyStop(true);  // immediate zero set points, route cancelled
    ROS_WARN("omni_driver: EMERGENCY STOP set: wheels held at zero, every command ignored");
  } else if (!req.data && was) {
    sup_->setEmergencyStop(false);
    ROS_WARN("omni_driver: emergency stop released");
  }
  res.success = true;
  res.message = sup_->emergencyStop() ? "emergency stop set" : "emergency stop released";
  return true;
}

// --------------------------------------------------------------------------
// Sample loop

void OmniDriver::logEventsLocked(const host::DriveStep& step) {
  const host::DriveEvents& e = step.events;
  if (e.calibration_done) ROS_INFO("omni_driver: gyro bias learnt; commands accepted");
  if (e.calibration_overdue) {
    ROS_ERROR(
        "omni_driver: the calibration time is over but the gyro bias is still not valid: the robot "
        "stays "
        "held still (check estimator.calibration_time_s and the IMU)");
  }
  if (e.watchdog_tripped) {
    watchdog_tripped_ = true;
    ROS_WARN("omni_driver: no cmd_vel for %.3f s (timeout %.3f s): ramping the wheels down",
             sup_->secondsSinceCommand(), runtime_.cmd_vel_timeout_s);
  }
  if (e.route_finished) {
    const host::RouteOutcome& o = sup_->routeOutcome();
    ROS_INFO("omni_driver: route %s, %s (at %.3f, %.3f, %.1f deg; %.4f m from the target)",
             o.timed_out ? "abandoned after its time budget" : "finished",
             o.reached ? "all waypoints reached" : "NOT reached within tolerance",
             o.end_estimate.x_m, o.end_estimate.y_m, o.end_estimate.yaw_rad * 180.0 / kPi,
             o.end_position_error_m);
    markers_dirty_ = true;
  }
}

void OmniDriver::run() {
  ros::AsyncSpinner spinner(1);
  spinner.start();
  SensorSample sample;
  host::BaseState state;
  Clock::time_point grid = Clock::now();
  Clock::time_point wake = grid;
  diag_since_ = Clock::now();
  const auto margin = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(params_.sample_wait_margin_s));
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s_));
  while (ros::ok()) {
    // The unpaced simulator has no clock of its own: sleep until the next
    // sample is due on a fixed wall-clock grid. A hardware backend's
    // waitForSample blocks until its telemetry arrives.
    if (pace_on_wall_grid_) std::this_thread::sleep_until(wake);
    // Wait outside the mutex (the io is thread-safe), then one supervisor step.
    const bool got = io_->waitForSample(sample, params_.sample_timeout_s);
    const Clock::time_point t_sample = Clock::now();
    bool reset_anchor = false;
    host::SimTruth truth{};
    bool publish_markers = false;
    visualization_msgs::MarkerArray markers;
    bool runtime_changed = false;
    bool calibrating = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const host::DriveStep& step = got ? sup_->onSample(sample) : sup_->onSampleTimeout();
      link_ = io_->status();
      logEventsLocked(step);
      if (got) {
        state = *step.base;
        calibrating = step.state == host::DriveState::kCalibrating;
        reset_anchor = odom_reset_pending_;
        odom_reset_pending_ = false;
        // Under mutex_: every other call into the simulator (set points from
        // the callbacks) is made under it too; this thread steps it.
        if (backend_.sim) truth = backend_.sim->groundTruth();
      }
      if (runtime_dirty_) {
        published_ = runtime_;
        runtime_dirty_ = false;
        runtime_changed = true;
      }
      if (markers_dirty_) {
        markers =
            waypointMarkers(sup_->routeStart(),
                            sup_->routeActive() ? sup_->routeWaypoints() : std::vector<Waypoint>{},
                            params_.odom_frame);
        markers_dirty_ = false;
        publish_markers = true;
      }
    }
    if (got) {
      // imu/data's per-axis gyro bias: the mean rate over the standstill calibration.
      if (calibrating && state.imu_valid) {
        for (int i = 0; i < 3; ++i) gyro_sum_rad_s_[i] += state.imu.gyro_rad_s[i];
        ++gyro_samples_;
      } else if (!calibrating && !gyro_bias_known_ && gyro_samples_ > 0) {
        for (int i = 0; i < 3; ++i)
          gyro_bias_rad_s_[i] = gyro_sum_rad_s_[i] / static_cast<double>(gyro_samples_);
        gyro_bias_known_ = true;
      }
    }
    // Publish outside the mutex.
    if (runtime_changed) {
      pose_cov_ = diagonalCovariance(published_.pose_covariance_diagonal);
      twist_cov_ = diagonalCovariance(published_.twist_covariance_diagonal);
    }
    if (got) {
      const ros::Time stamp =
          params_.sim_publish_clock ? ros::Time(sample.stamp_s) : ros::Time::now();
      if (params_.sim_publish_clock) {
        rosgraph_msgs::Clock c;
        c.clock = stamp;
        clock_pub_.publish(c);
      }
      publish(state, stamp);
      if (backend_.sim) {
        fillOdometry(truth.pose, truth.twist_body, params_.world_frame, params_.base_frame,
                     boost::array<double, 36>{}, boost::array<double, 36>{}, truth_msg_);
        truth_msg_.header.stamp = stamp;
        ground_truth_pub_.publish(truth_msg_);
        // world -> odom such that world -> odom -> base = the true pose.
        if (reset_anchor)
          publishWorldToOdom(compose(truth.pose, relativePose(state.estimate.pose, Pose2{})));
      }
      ++diag_samples_;
      last_state_ = state;
    } else {
      ROS_WARN_THROTTLE(1.0, "omni_driver: no sample from the %s backend within %.3f s",
                        params_.backend.c_str(), params_.sample_timeout_s);
    }
    if (publish_markers) {
      for (auto& m : markers.markers) m.header.stamp = ros::Time::now();
      markers_pub_.publish(markers);
    }
    const double loop_s = seconds(Clock::now() - t_sample);
    max_loop_s_ = std::max(max_loop_s_, loop_s);
    updater_.update();
    // Next wake-up: the next point of a fixed grid (one period apart, so the
    // loop cannot drift behind the backend's own schedule), less the margin;
    // re-anchored after a stall of more than a period.
    grid += period;
    if (grid < t_sample - period) grid = t_sample;
    wake = grid - margin;
  }
  spinner.stop();
  std::lock_guard<std::mutex> lock(mutex_);
  sup_->stopNow();  // a stopped driver leaves the robot still (SIGINT, SIGTERM, rosnode kill)
}

void OmniDriver::publish(const host::BaseState& s, const ros::Time& stamp) {
  fillOdometry(s.estimate.pose, s.estimate.twist, params_.odom_frame, params_.base_frame, pose_cov_,
               twist_cov_, odom_msg_);
  odom_msg_.header.stamp = stamp;
  odom_pub_.publish(odom_msg_);
  if (published_.publish_tf) {
    fillTransform(s.estimate.pose, params_.odom_frame, params_.base_frame, tf_msg_);
    tf_msg_.header.stamp = stamp;
    tf_.sendTransform(tf_msg_);
  }
  updateJointState(s, s.dt_s, joint_msg_);
  joint_msg_.header.stamp = stamp;
  joint_pub_.publish(joint_msg_);
  if (s.imu_valid) {
    fillImuRaw(s, params_.imu_frame, imu_noise_, imu_raw_msg_);
    imu_raw_msg_.header.stamp = stamp;
    imu_raw_pub_.publish(imu_raw_msg_);
    if (gyro_bias_known_) {  // imu/data is bias-corrected: only once the bias is known
      fillImu(s, params_.imu_frame, imu_noise_, gyro_bias_rad_s_,
              published_.pose_covariance_diagonal[5], imu_msg_);
      imu_msg_.header.stamp = stamp;
      imu_pub_.publish(imu_msg_);
    }
    fillMagneticField(s, params_.imu_frame, imu_noise_, mag_msg_);
    mag_msg_.header.stamp = stamp;
    mag_pub_.publish(mag_msg_);
  }
}

// --------------------------------------------------------------------------
// Diagnostics (loop thread, from updater_.update())

void OmniDriver::diagLink(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  LinkStatus link;
  std::uint64_t timeouts = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    link = link_;
    timeouts = sup_->sampleTimeouts();
  }
  using diagnostic_msgs::DiagnosticStatus;
  if (!link.connected) {
    stat.summary(DiagnosticStatus::ERROR,
                 "disconnected" + (link.message.empty() ? "" : ": " + link.message));
  } else if (link.fault) {
    stat.summary(DiagnosticStatus::ERROR, "fault: " + link.message);
  } else if (!link.message.empty()) {
    stat.summary(DiagnosticStatus::WARN, link.message);
  } else {
    stat.summary(DiagnosticStatus::OK, "connected");
  }
  stat.add("backend", params_.backend);
  stat.add("samples received", link.samples_received);
  stat.add("samples lost", link.samples_lost);
  stat.add("sample timeouts", timeouts);
  for (int i = 0; i < link.num_counters; ++i)
    stat.add(link.counters[i].name, link.counters[i].value);
}

void OmniDriver::diagLoop(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const Clock::time_point now = Clock::now();
  const double window = seconds(now - diag_since_);
  if (window > 0.0) diag_rate_hz_ = static_cast<double>(diag_samples_) / window;
  diag_max_loop_s_ = max_loop_s_;
  diag_samples_ = 0;
  max_loop_s_ = 0.0;
  diag_since_ = now;
  const double expected = 1.0 / period_s_;
  using diagnostic_msgs::DiagnosticStatus;
  if (diag_rate_hz_ < 0.9 * expected) {
    stat.summaryf(DiagnosticStatus::WARN, "sample rate %.1f Hz, expected %.1f Hz", diag_rate_hz_,
                  expected);
  } else {
    stat.summaryf(DiagnosticStatus::OK, "%.1f Hz", diag_rate_hz_);
  }
  stat.add("expected rate [Hz]", expected);
  stat.add("measured rate [Hz]", diag_rate_hz_);
  stat.add("max publish time [ms]", diag_max_loop_s_ * 1e3);
}

void OmniDriver::diagCommand(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  using diagnostic_msgs::DiagnosticStatus;
  const host::DriveState st = sup_->state();
  const char* mode = host::toString(st);
  if (st == host::DriveState::kEmergencyStop) {
    stat.summary(DiagnosticStatus::WARN, "emergency stop set");
  } else if (st == host::DriveState::kCalibrating) {
    stat.summary(DiagnosticStatus::OK, "learning the gyro bias at standstill");
  } else if (watchdog_tripped_) {
    stat.summary(DiagnosticStatus::WARN, "cmd_vel watchdog tripped: wheels ramped to zero");
  } else {
    stat.summaryf(DiagnosticStatus::OK, "%s", mode);
  }
  const host::Deceleration& d = sup_->watchdogDeceleration();
  stat.add("mode", mode);
  stat.add("emergency stop", sup_->emergencyStop());
  stat.add("calibrating", st == host::DriveState::kCalibrating);
  stat.add("cmd_vel timeout [s]", runtime_.cmd_vel_timeout_s);
  stat.addf("watchdog deceleration [m/s^2, m/s^2, rad/s^2]", "%g, %g, %g", d.ax_m_s2, d.ay_m_s2,
            d.alpha_rad_s2);
  stat.add("watchdog tripped", watchdog_tripped_);
  stat.add("watchdog trips", sup_->watchdogTrips());
  stat.add("rejected non-finite commands", rejected_commands_);
  if (sup_->routeActive()) stat.add("route waypoints", sup_->routeWaypoints().size());
}

}  // namespace ros_driver
}  // namespace omni

namespace omni {
namespace ros_driver {

void OmniDriver::diagImu(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  using diagnostic_msgs::DiagnosticStatus;
  const host::BaseState& s = last_state_;
  if (!s.imu_valid) {
    stat.summary(DiagnosticStatus::WARN, "no IMU reading yet");
  } else if (!gyro_bias_known_) {
    stat.summary(DiagnosticStatus::OK,
                 "learning the gyro bias at standstill (imu/data starts after it)");
  } else {
    stat.summary(DiagnosticStatus::OK, "bias-corrected rates on imu/data");
  }
  static const char* const kAxis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    stat.add(std::string("gyro bias ") + kAxis[i] + " [rad/s]", gyro_bias_rad_s_[i]);
    stat.add(std::string("accel ") + kAxis[i] + " [m/s^2]", s.imu.accel_m_s2[i]);
  }
  stat.add("calibration samples", gyro_samples_);
}

void OmniDriver::diagMotors(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  using diagnostic_msgs::DiagnosticStatus;
  std::array<double, kNumWheels> setpoints{};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    setpoints = sup_->lastSetpoints();
  }
  double worst = 0.0;
  for (int i = 0; i < kNumWheels; ++i) {
    worst = std::max(worst, std::abs(setpoints[i]) / config_.max_wheel_speed_rad_s);
    stat.add("wheel " + std::to_string(i + 1) + " set point [rad/s]", setpoints[i]);
    stat.add("wheel " + std::to_string(i + 1) + " measured [rad/s]",
             last_state_.wheel_speed_rad_s[i]);
  }
  stat.add("max wheel speed [rad/s]", config_.max_wheel_speed_rad_s);
  if (worst >= 0.999) {
    stat.summary(DiagnosticStatus::WARN,
                 "a wheel set point is at the speed limit (commands are scaled down)");
  } else {
    stat.summaryf(DiagnosticStatus::OK, "peak set point %.0f %% of the limit", worst * 100.0);
  }
}

}  // namespace ros_driver
}  // namespace omni
