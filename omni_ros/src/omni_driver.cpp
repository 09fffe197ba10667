#include "omni_ros/omni_driver.hpp"

#include <rosgraph_msgs/Clock.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "omni_host/backend.hpp"
#include "omni_sim/sim_robot.hpp"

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

}  // namespace

OmniDriver::OmniDriver(const ros::NodeHandle& nh, const ros::NodeHandle& pnh)
    : nh_(nh), pnh_(pnh), params_(readDriverParams(pnh)), updater_(nh, pnh) {
  warnUnknownParameters(pnh_);
  const std::string robot_yaml = orDefault(params_.robot_config, "robot.yaml");
  const std::string control_yaml = orDefault(params_.control_config, "control.yaml");
  config_ = host::loadHostConfig(robot_yaml, control_yaml);

  host::BackendOptions options;
  options.kind = params_.backend;
  options.robot_yaml = robot_yaml;
  options.noise = params_.sim_noise;
  options.seed = static_cast<std::uint64_t>(params_.sim_seed);
  // The driver paces the simulator itself (run(): it sleeps outside its
  // mutex, then steps one sample period), so the simulator's own pacing,
  // which would sleep inside the mutex and starve the cmd_vel callbacks, is off.
  options.realtime = false;
  options.port = params_.serial_port;
  options.baud = params_.serial_baud;
  io_ = host::openBackend(options, &sim_);
  const Pose2 initial{params_.sim_initial_pose[0], params_.sim_initial_pose[1], params_.sim_initial_pose[2]};
  if (sim_ != nullptr) {
    const sim::ArenaBounds a = sim_->arena();
    if (std::abs(initial.x_m) > a.half_x_m || std::abs(initial.y_m) > a.half_y_m) {
      throw ParameterError("parameter '~sim/initial_pose' = [" + std::to_string(initial.x_m) + ", " +
                           std::to_string(initial.y_m) + ", " + std::to_string(initial.yaw_rad) +
                           "]: the position must lie inside the arena, x in [" + std::to_string(-a.half_x_m) +
                           ", " + std::to_string(a.half_x_m) + "], y in [" + std::to_string(-a.half_y_m) +
                           ", " + std::to_string(a.half_y_m) + "]");
    }
    sim_->setPacing(false);
    sim_->resetPose(initial);
  }
  period_s_ = io_->info().sample_period_s;
  controller_ = std::make_unique<host::BaseController>(config_, io_->info());
  controller_->reset(Pose2{});
  follower_ = std::make_unique<WaypointFollower<kMaxWaypoints>>(config_.route);

  pose_cov_ = diagonalCovariance(params_.pose_covariance_diagonal);
  twist_cov_ = diagonalCovariance(params_.twist_covariance_diagonal);
  imu_noise_ = ImuNoise{params_.imu_orientation_stddev_rad, params_.imu_angular_velocity_stddev_rad_s,
                        params_.imu_linear_acceleration_stddev_m_s2, params_.imu_magnetic_field_stddev_t};
  joint_msg_ = makeJointState();
  setpoint_msg_.name.assign(jointNames().begin(), jointNames().begin() + kNumWheels);
  setpoint_msg_.velocity.assign(kNumWheels, 0.0);

  // Publishers (relative names: the node can be pushed into a namespace).
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
  imu_pub_ = nh_.advertise<sensor_msgs::Imu>("imu/data", 10);
  mag_pub_ = nh_.advertise<sensor_msgs::MagneticField>("imu/mag", 10);
  joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("waypoint_markers", 1, true);
  setpoints_pub_ = pnh_.advertise<sensor_msgs::JointState>("wheel_setpoints", 10);
  if (sim_ != nullptr) {
    ground_truth_pub_ = nh_.advertise<nav_msgs::Odometry>("ground_truth/odom", 10);
    arena_pub_ = nh_.advertise<visualization_msgs::Marker>("arena", 1, true);
    if (params_.sim_publish_clock) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    static_tf_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
    publishWorldToOdom(initial);
    const sim::ArenaBounds a = sim_->arena();
    arena_pub_.publish(arenaMarker(a.half_x_m, a.half_y_m, params_.world_frame));
  }
  markers_pub_.publish(waypointMarkers(Pose2{}, {}, params_.odom_frame));

  const auto nodelay = ros::TransportHints().tcpNoDelay();
  cmd_vel_sub_ = nh_.subscribe("cmd_vel", 1, &OmniDriver::onCmdVel, this, nodelay);
  goal_sub_ = nh_.subscribe("move_base_simple/goal", 1, &OmniDriver::onGoal, this, nodelay);
  path_sub_ = nh_.subscribe("waypoints", 1, &OmniDriver::onPath, this, nodelay);
  reset_srv_ = pnh_.advertiseService("reset_odometry", &OmniDriver::onResetOdometry, this);
  estop_srv_ = pnh_.advertiseService("emergency_stop", &OmniDriver::onEmergencyStop, this);

  updater_.setHardwareID(params_.backend == "sim" ? "omni_sim" : params_.serial_port);
  updater_.add("backend link", this, &OmniDriver::diagLink);
  updater_.add("sample loop", this, &OmniDriver::diagLoop);
  updater_.add("command", this, &OmniDriver::diagCommand);

  ROS_INFO("omni_driver: backend %s, %.0f Hz samples, odom '%s' -> '%s' (tf %s), cmd_vel timeout %.3f s, "
           "gyro calibration %.1f s",
           params_.backend.c_str(), 1.0 / period_s_, params_.odom_frame.c_str(), params_.base_frame.c_str(),
           params_.publish_tf ? "on" : "off", params_.cmd_vel_timeout_s, config_.calibration_time_s);
}

OmniDriver::~OmniDriver() {
  if (io_) {
    std::lock_guard<std::mutex> lock(mutex_);
    io_->setWheelSpeeds(controller_->stop());
  }
}

void OmniDriver::publishWorldToOdom(const Pose2& world_pose_of_odom) {
  geometry_msgs::TransformStamped t;
  fillTransform(world_pose_of_odom, params_.world_frame, params_.odom_frame, t);
  t.header.stamp = ros::Time::now();
  static_tf_->sendTransform(t);
}

bool OmniDriver::calibratingLocked() const { return calibration_s_ < config_.calibration_time_s; }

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
  if (estop_) {
    ROS_WARN_THROTTLE(2.0, "omni_driver: emergency stop is set; cmd_vel ignored");
    return;
  }
  if (calibratingLocked()) {
    ROS_WARN_THROTTLE(1.0, "omni_driver: learning the gyro bias at standstill (%.1f s left); cmd_vel ignored",
                      config_.calibration_time_s - calibration_s_);
    return;
  }
  if (mode_ == Mode::kRoute) cancelRouteLocked("cmd_vel received");
  const Clock::time_point now = Clock::now();
  mode_ = Mode::kVelocity;
  target_ = twist;
  last_cmd_ = now;
  if (watchdog_tripped_) {
    ROS_INFO("omni_driver: cmd_vel resumed");
    watchdog_tripped_ = false;
  }
  controlLocked(now);  // set points out now, not at the next sample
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
    if (mode_ == Mode::kRoute) cancelRouteLocked("empty waypoint list received");
    return;
  }
  startRouteLocked(wps, "waypoint route");
}

void OmniDriver::startRouteLocked(const std::vector<Waypoint>& wps, const char* what) {
  if (estop_) {
    ROS_WARN("omni_driver: emergency stop is set; %s ignored", what);
    return;
  }
  if (calibratingLocked()) {
    ROS_WARN("omni_driver: still learning the gyro bias; %s ignored", what);
    return;
  }
  const Pose2 start = controller_->state().estimate.pose;
  try {
    follower_->start(start, wps.data(), static_cast<int>(wps.size()));
  } catch (const std::invalid_argument& e) {
    ROS_WARN("omni_driver: %s rejected: %s", what, e.what());
    return;
  }
  mode_ = Mode::kRoute;
  route_ = wps;
  route_start_ = start;
  markers_dirty_ = true;
  ROS_INFO("omni_driver: %s started: %zu waypoint(s), last (%.3f, %.3f), planned %.1f s", what, wps.size(),
           wps.back().x_m, wps.back().y_m, follower_->plannedDurationS());
}

void OmniDriver::cancelRouteLocked(const char* why) {
  ROS_INFO("omni_driver: route cancelled (%s)", why);
  route_.clear();
  markers_dirty_ = true;
  mode_ = Mode::kIdle;
  target_ = Twist2{};
}

bool OmniDriver::onResetOdometry(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (mode_ == Mode::kRoute) cancelRouteLocked("odometry reset");
  controller_->reset(Pose2{});
  odom_reset_pending_ = true;  // the loop re-anchors world -> odom (simulation)
  ROS_INFO("omni_driver: odometry reset to the origin of '%s'", params_.odom_frame.c_str());
  return true;
}

bool OmniDriver::onEmergencyStop(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (req.data && !estop_) {
    if (mode_ == Mode::kRoute) cancelRouteLocked("emergency stop");
    mode_ = Mode::kIdle;
    target_ = Twist2{};
    estop_ = true;
    sendLocked(controller_->stop(), Clock::now());
    ROS_WARN("omni_driver: EMERGENCY STOP set: wheels held at zero, every command ignored");
  } else if (!req.data && estop_) {
    estop_ = false;
    ROS_WARN("omni_driver: emergency stop released");
  }
  res.success = true;
  res.message = estop_ ? "emergency stop set" : "emergency stop released";
  return true;
}

// --------------------------------------------------------------------------
// Control (mutex_ held)

void OmniDriver::sendLocked(const std::array<double, kNumWheels>& wheels, Clock::time_point now) {
  io_->setWheelSpeeds(wheels);
  last_send_ = now;
  last_setpoints_ = wheels;
  if (setpoints_pub_.getNumSubscribers() > 0) {
    setpoint_msg_.header.stamp = ros::Time::now();
    for (int i = 0; i < kNumWheels; ++i) setpoint_msg_.velocity[i] = wheels[i];
    setpoints_pub_.publish(setpoint_msg_);
  }
}

void OmniDriver::controlLocked(Clock::time_point now) {
  // The limiter's step: time since the last send, at most two sample periods
  // (a long pause must not allow a jump).
  const double dt = std::min(seconds(now - last_send_), 2.0 * period_s_);
  if (estop_ || calibratingLocked()) {
    sendLocked(controller_->stop(), now);
    return;
  }
  if (mode_ == Mode::kVelocity && params_.cmd_vel_timeout_s > 0.0 &&
      seconds(now - last_cmd_) > params_.cmd_vel_timeout_s) {
    // A stream that ended on a zero command is a normal stop, not a trip.
    const bool moving = target_.vx_m_s != 0.0 || target_.vy_m_s != 0.0 || target_.wz_rad_s != 0.0;
    mode_ = Mode::kIdle;
    target_ = Twist2{};
    if (moving) {
      watchdog_tripped_ = true;
      ++watchdog_trips_;
      ROS_WARN("omni_driver: no cmd_vel for %.3f s (timeout %.3f s): stopping the wheels",
               seconds(now - last_cmd_), params_.cmd_vel_timeout_s);
    }
  }
  switch (mode_) {
    case Mode::kIdle:
      sendLocked(controller_->stop(), now);
      break;
    case Mode::kVelocity:
    case Mode::kRoute:
      sendLocked(controller_->command(target_, dt), now);
      break;
  }
}

// --------------------------------------------------------------------------
// Sample loop

void OmniDriver::run() {
  ros::AsyncSpinner spinner(1);
  spinner.start();
  SensorSample sample;
  host::BaseState state;
  Clock::time_point grid = Clock::now();
  Clock::time_point wake = grid;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_send_ = Clock::now();
  }
  diag_since_ = Clock::now();
  const auto margin = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(params_.sample_wait_margin_s));
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s_));
  bool have_sample = false;
  while (ros::ok()) {
    bool got = false;
    if (sim_ != nullptr) {
      // Simulation: sleep without the mutex until the next sample is due on
      // the wall clock, then step the (unpaced) simulator under the mutex;
      // a step of one sample period takes about 0.1 ms.
      std::this_thread::sleep_until(wake);
    } else {
      // Hardware: the backend is thread-safe and blocks until telemetry
      // arrives; wait for it without the mutex so callbacks are never held up.
      got = io_->waitForSample(sample, params_.sample_timeout_s);
    }
    bool reset_anchor = false;
    Pose2 truth_pose{};
    Twist2 truth_twist{};
    bool publish_markers = false;
    visualization_msgs::MarkerArray markers;
    Clock::time_point t_sample;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (sim_ != nullptr) got = io_->waitForSample(sample, params_.sample_timeout_s);
      t_sample = Clock::now();
      link_ = io_->status();
      if (got) {
        ++samples_;
        state = controller_->update(sample);
        if (calibratingLocked()) calibration_s_ += state.dt_s;
        if (mode_ == Mode::kRoute) {
          const FollowerOutput out = follower_->update(state.estimate.pose, state.dt_s);
          target_ = out.command;
          if (out.done) {
            const bool ok = follower_->allReached();
            ROS_INFO("omni_driver: route finished, %s (at %.3f, %.3f, %.1f deg)",
                     ok ? "all waypoints reached" : "some waypoints NOT reached within tolerance",
                     state.estimate.pose.x_m, state.estimate.pose.y_m, state.estimate.pose.yaw_rad * 180.0 / M_PI);
            route_.clear();
            markers_dirty_ = true;
            mode_ = Mode::kIdle;
            target_ = Twist2{};
          }
        }
        if (sim_ != nullptr) {
          const sim::GroundTruth g = sim_->groundTruth();
          truth_pose = g.pose;
          truth_twist = g.twist_body;
          reset_anchor = odom_reset_pending_;
          odom_reset_pending_ = false;
        }
      } else {
        ++sample_timeouts_;
      }
      controlLocked(t_sample);
      if (markers_dirty_) {
        markers = waypointMarkers(route_start_, route_, params_.odom_frame);
        markers_dirty_ = false;
        publish_markers = true;
      }
    }
    // Publish outside the mutex.
    if (got) {
      const ros::Time stamp = params_.sim_publish_clock ? ros::Time(sample.stamp_s) : ros::Time::now();
      if (params_.sim_publish_clock) {
        rosgraph_msgs::Clock c;
        c.clock = stamp;
        clock_pub_.publish(c);
      }
      publish(state, stamp);
      if (sim_ != nullptr) {
        fillOdometry(truth_pose, truth_twist, params_.world_frame, params_.base_frame, boost::array<double, 36>{},
                     boost::array<double, 36>{}, truth_msg_);
        truth_msg_.header.stamp = stamp;
        ground_truth_pub_.publish(truth_msg_);
        if (reset_anchor) publishWorldToOdom(truth_pose);
      }
      ++diag_samples_;
      have_sample = true;
    } else {
      ROS_WARN_THROTTLE(1.0, "omni_driver: no sample from the %s backend within %.3f s", params_.backend.c_str(),
                        params_.sample_timeout_s);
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
    (void)have_sample;
  }
  spinner.stop();
  std::lock_guard<std::mutex> lock(mutex_);
  io_->setWheelSpeeds(controller_->stop());
}

void OmniDriver::publish(const host::BaseState& s, const ros::Time& stamp) {
  fillOdometry(s.estimate.pose, s.estimate.twist, params_.odom_frame, params_.base_frame, pose_cov_, twist_cov_,
               odom_msg_);
  odom_msg_.header.stamp = stamp;
  odom_pub_.publish(odom_msg_);
  if (params_.publish_tf) {
    fillTransform(s.estimate.pose, params_.odom_frame, params_.base_frame, tf_msg_);
    tf_msg_.header.stamp = stamp;
    tf_.sendTransform(tf_msg_);
  }
  updateJointState(s, s.dt_s, joint_msg_);
  joint_msg_.header.stamp = stamp;
  joint_pub_.publish(joint_msg_);
  if (s.imu_valid) {
    fillImu(s, params_.imu_frame, imu_noise_, imu_msg_);
    imu_msg_.header.stamp = stamp;
    imu_pub_.publish(imu_msg_);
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
    timeouts = sample_timeouts_;
  }
  using diagnostic_msgs::DiagnosticStatus;
  if (!link.connected) {
    stat.summary(DiagnosticStatus::ERROR, "disconnected" + (link.message.empty() ? "" : ": " + link.message));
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
  for (int i = 0; i < link.num_counters; ++i) stat.add(link.counters[i].name, link.counters[i].value);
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
    stat.summaryf(DiagnosticStatus::WARN, "sample rate %.1f Hz, expected %.1f Hz", diag_rate_hz_, expected);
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
  const char* mode = mode_ == Mode::kIdle ? "idle" : mode_ == Mode::kVelocity ? "cmd_vel" : "route";
  if (estop_) {
    stat.summary(DiagnosticStatus::WARN, "emergency stop set");
  } else if (calibratingLocked()) {
    stat.summary(DiagnosticStatus::OK, "learning the gyro bias at standstill");
  } else if (watchdog_tripped_) {
    stat.summary(DiagnosticStatus::WARN, "cmd_vel watchdog tripped: wheels stopped");
  } else {
    stat.summaryf(DiagnosticStatus::OK, "%s", mode);
  }
  stat.add("mode", mode);
  stat.add("emergency stop", estop_);
  stat.add("calibrating", calibratingLocked());
  stat.add("cmd_vel timeout [s]", params_.cmd_vel_timeout_s);
  stat.add("watchdog tripped", watchdog_tripped_);
  stat.add("watchdog trips", watchdog_trips_);
  stat.add("rejected non-finite commands", rejected_commands_);
  if (mode_ == Mode::kRoute) stat.add("route waypoints", route_.size());
  for (int i = 0; i < kNumWheels; ++i) {
    stat.add("wheel " + std::to_string(i + 1) + " set point [rad/s]", last_setpoints_[i]);
  }
}

}  // namespace ros_driver
}  // namespace omni
