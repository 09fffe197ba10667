#include "omni_host/host_config.hpp"

#include <cstdlib>
#include <filesystem>

#include "omni_core/angles.hpp"
#include "omni_host/yaml_util.hpp"

namespace omni {
namespace host {

namespace {

void loadGeometry(const std::string& file, HostConfig& c) {
  const YAML::Node root = yamlLoadFile(file);
  const YAML::Node wheels = yamlChild(file, root, "", "wheels");
  c.wheel_radius_m = yamlNumber(file, wheels, "wheels", "radius_m");
  c.wheel_distance_m = yamlNumber(file, wheels, "wheels", "distance_m");
  const YAML::Node motor = yamlChild(file, root, "", "motor");
  c.motor_counts_per_wheel_rev = yamlNumber(file, motor, "motor", "encoder_counts_per_wheel_rev");
  c.motor_counter_bits = yamlInt(file, motor, "motor", "counter_bits");
  const YAML::Node fol = yamlChild(file, root, "", "followers");
  c.follower_counter_bits = yamlInt(file, fol, "followers", "counter_bits");
  const YAML::Node list = yamlChild(file, fol, "followers", "list");
  if (!list.IsSequence() || list.size() != 3) {
    yamlFail(file, list, "followers.list", "expected a list of exactly 3 followers");
  }
  for (int k = 0; k < 3; ++k) {
    const std::string p = "followers.list[" + std::to_string(k) + "]";
    const YAML::Node f = list[k];
    const YAML::Node pos = yamlChild(file, f, p, "position_m");
    const YAML::Node dir = yamlChild(file, f, p, "rolling_direction");
    if (!pos.IsSequence() || pos.size() != 2) yamlFail(file, pos, p + ".position_m", "expected [x, y]");
    if (!dir.IsSequence() || dir.size() != 2) yamlFail(file, dir, p + ".rolling_direction", "expected [x, y]");
    c.followers[k].position_m = {yamlNumberAt(file, pos[0], p + ".position_m[0]"),
                                 yamlNumberAt(file, pos[1], p + ".position_m[1]")};
    c.followers[k].rolling_direction = {yamlNumberAt(file, dir[0], p + ".rolling_direction[0]"),
                                        yamlNumberAt(file, dir[1], p + ".rolling_direction[1]")};
    c.followers[k].wheel_diameter_m = yamlNumber(file, f, p, "wheel_diameter_m");
    c.followers[k].counts_per_rev = yamlNumber(file, f, p, "counts_per_rev");
  }
  yamlValidated(file, fol, "followers", [&] { return FollowerOdometry(c.followers), 0; });
}

void loadControl(const std::string& file, HostConfig& c) {
  const YAML::Node root = yamlLoadFile(file);
  yamlOnlyKeys(file, root, "", {"limits", "estimator", "position_controller", "route"});

  const YAML::Node lim = yamlChild(file, root, "", "limits");
  yamlOnlyKeys(file, lim, "limits",
               {"max_wheel_speed_rad_s", "max_vx_m_s", "max_vy_m_s", "max_wz_rad_s", "max_ax_m_s2",
                "max_ay_m_s2", "max_alpha_rad_s2"});
  c.max_wheel_speed_rad_s = yamlNumber(file, lim, "limits", "max_wheel_speed_rad_s");
  if (!(c.max_wheel_speed_rad_s > 0.0)) {
    yamlFail(file, lim["max_wheel_speed_rad_s"], "limits.max_wheel_speed_rad_s", "must be > 0");
  }
  c.limits.max_vx_m_s = yamlNumber(file, lim, "limits", "max_vx_m_s");
  c.limits.max_vy_m_s = yamlNumber(file, lim, "limits", "max_vy_m_s");
  c.limits.max_wz_rad_s = yamlNumber(file, lim, "limits", "max_wz_rad_s");
  c.limits.max_ax_m_s2 = yamlNumber(file, lim, "limits", "max_ax_m_s2", true);
  c.limits.max_ay_m_s2 = yamlNumber(file, lim, "limits", "max_ay_m_s2", true);
  c.limits.max_alpha_rad_s2 = yamlNumber(file, lim, "limits", "max_alpha_rad_s2", true);
  yamlValidated(file, lim, "limits", [&] { return validateTwistLimits(c.limits), 0; });

  const YAML::Node est = yamlChild(file, root, "", "estimator");
  yamlOnlyKeys(file, est, "estimator",
               {"gyro_weight", "use_magnetometer", "heading_time_constant_s", "gyro_bias_tau_s",
                "gyro_bias_settle_s", "calibration_time_s"});
  c.estimator.followers = c.followers;
  c.estimator.follower_counter_bits = c.follower_counter_bits;
  c.estimator.gyro_weight = yamlNumber(file, est, "estimator", "gyro_weight");
  c.use_magnetometer = yamlBool(file, est, "estimator", "use_magnetometer");
  c.estimator.heading_time_constant_s = yamlNumber(file, est, "estimator", "heading_time_constant_s");
  c.estimator.gyro_bias.tau_s = yamlNumber(file, est, "estimator", "gyro_bias_tau_s");
  c.estimator.gyro_bias.settle_time_s = yamlNumber(file, est, "estimator", "gyro_bias_settle_s");
  c.calibration_time_s = yamlNumber(file, est, "estimator", "calibration_time_s");
  if (c.calibration_time_s < 0.0) {
    yamlFail(file, est["calibration_time_s"], "estimator.calibration_time_s", "must be >= 0");
  }
  yamlValidated(file, est, "estimator", [&] { return PoseEstimator(c.estimator), 0; });

  const YAML::Node pc = yamlChild(file, root, "", "position_controller");
  yamlOnlyKeys(file, pc, "position_controller",
               {"kp_xy_per_s", "ti_xy_s", "kp_yaw_per_s", "ti_yaw_s", "max_correction_m_s",
                "max_correction_rad_s"});
  const double kp_xy = yamlNumber(file, pc, "position_controller", "kp_xy_per_s");
  const double ti_xy = yamlNumber(file, pc, "position_controller", "ti_xy_s", true);
  const double kp_yaw = yamlNumber(file, pc, "position_controller", "kp_yaw_per_s");
  const double ti_yaw = yamlNumber(file, pc, "position_controller", "ti_yaw_s", true);
  const double max_xy = yamlNumber(file, pc, "position_controller", "max_correction_m_s");
  const double max_yaw = yamlNumber(file, pc, "position_controller", "max_correction_rad_s");
  PositionControllerConfig& ctl = c.route.controller;
  ctl.x = PidConfig{{kp_xy, ti_xy, 0.0}, 0.0, -max_xy, max_xy, AntiWindup::kClamping, 0.0};
  ctl.y = ctl.x;
  ctl.yaw = PidConfig{{kp_yaw, ti_yaw, 0.0}, 0.0, -max_yaw, max_yaw, AntiWindup::kClamping, 0.0};
  ctl.limits = c.limits;
  yamlValidated(file, pc, "position_controller", [&] { return PositionController(ctl), 0; });

  const YAML::Node r = yamlChild(file, root, "", "route");
  yamlOnlyKeys(file, r, "route",
               {"max_speed_m_s", "max_accel_m_s2", "max_yaw_rate_rad_s", "max_yaw_accel_rad_s2",
                "position_tolerance_m", "heading_tolerance_deg", "settle_timeout_s"});
  c.route.max_speed_m_s = yamlNumber(file, r, "route", "max_speed_m_s");
  c.route.max_accel_m_s2 = yamlNumber(file, r, "route", "max_accel_m_s2");
  c.route.max_yaw_rate_rad_s = yamlNumber(file, r, "route", "max_yaw_rate_rad_s");
  c.route.max_yaw_accel_rad_s2 = yamlNumber(file, r, "route", "max_yaw_accel_rad_s2");
  c.route.position_tolerance_m = yamlNumber(file, r, "route", "position_tolerance_m");
  c.route.heading_tolerance_rad = degToRad(yamlNumber(file, r, "route", "heading_tolerance_deg"));
  c.route.settle_timeout_s = yamlNumber(file, r, "route", "settle_timeout_s");
  yamlValidated(file, r, "route", [&] { return validateFollowerConfig(c.route), 0; });
}

}  // namespace

HostConfig loadHostConfig(const std::string& robot_yaml, const std::string& control_yaml) {
  HostConfig c;
  c.robot_file = robot_yaml;
  c.control_file = control_yaml;
  loadGeometry(robot_yaml, c);
  loadControl(control_yaml, c);
  return c;
}

std::string defaultConfigDir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("OMNI_ROBOT_CONFIG_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
#ifdef OMNI_ROBOT_INSTALL_CONFIG_DIR
  if (fs::exists(fs::path(OMNI_ROBOT_INSTALL_CONFIG_DIR) / "robot.yaml")) {
    return OMNI_ROBOT_INSTALL_CONFIG_DIR;
  }
#endif
#ifdef OMNI_ROBOT_SOURCE_CONFIG_DIR
  return OMNI_ROBOT_SOURCE_CONFIG_DIR;
#else
  return "config";
#endif
}

}  // namespace host
}  // namespace omni
