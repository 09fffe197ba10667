#include "omni_ros/reconfigure.hpp"

#include <omni_robot/DriverConfig.h>

#include <string>

namespace omni {
namespace ros_driver {

namespace {

omni_robot::DriverConfig toDriverConfig(const RuntimeParams& p) {
  omni_robot::DriverConfig c = omni_robot::DriverConfig::__getDefault__();
  c.max_vx_m_s = p.limits.max_vx_m_s;
  c.max_vy_m_s = p.limits.max_vy_m_s;
  c.max_wz_rad_s = p.limits.max_wz_rad_s;
  c.max_ax_m_s2 = p.limits.max_ax_m_s2;
  c.max_ay_m_s2 = p.limits.max_ay_m_s2;
  c.max_alpha_rad_s2 = p.limits.max_alpha_rad_s2;
  c.cmd_vel_timeout = p.cmd_vel_timeout_s;
  c.publish_tf = p.publish_tf;
  c.pose_covariance_x = p.pose_covariance_diagonal[0];
  c.pose_covariance_y = p.pose_covariance_diagonal[1];
  c.pose_covariance_yaw = p.pose_covariance_diagonal[5];
  c.twist_covariance_x = p.twist_covariance_diagonal[0];
  c.twist_covariance_y = p.twist_covariance_diagonal[1];
  c.twist_covariance_yaw = p.twist_covariance_diagonal[5];
  c.watchdog_ax_m_s2 = p.watchdog_ax_m_s2;
  c.watchdog_ay_m_s2 = p.watchdog_ay_m_s2;
  c.watchdog_alpha_rad_s2 = p.watchdog_alpha_rad_s2;
  return c;
}

}  // namespace

dynamic_reconfigure::ConfigDescription reconfigureDescription(const RuntimeParams& current) {
  dynamic_reconfigure::ConfigDescription d = omni_robot::DriverConfig::__getDescriptionMessage__();
  toDriverConfig(current).__toMessage__(d.dflt);
  return d;
}

dynamic_reconfigure::Config toConfigMessage(const RuntimeParams& p) {
  dynamic_reconfigure::Config m;
  toDriverConfig(p).__toMessage__(m);
  return m;
}

RuntimeParams applyReconfigure(const RuntimeParams& current,
                               const dynamic_reconfigure::Config& request) {
  RuntimeParams next = current;
  for (const auto& kv : request.doubles) {
    double* field = runtimeField(next, kv.name);
    if (field == nullptr) {
      throw ParameterError("parameter '~" + kv.name + "': not a number parameter of omni_driver");
    }
    *field = kv.value;
  }
  for (const auto& kv : request.bools) {
    if (kv.name != "publish_tf") {
      throw ParameterError("parameter '~" + kv.name +
                           "': not a true/false parameter of omni_driver");
    }
    next.publish_tf = kv.value;
  }
  if (!request.ints.empty() || !request.strs.empty()) {
    const std::string name =
        request.ints.empty() ? request.strs.front().name : request.ints.front().name;
    throw ParameterError("parameter '~" + name + "': not a run-time parameter of omni_driver");
  }
  validate(next);  // every range, with its name; nothing applied on failure
  return next;
}

}  // namespace ros_driver
}  // namespace omni
