/// @file fake_robot.hpp
/// @brief Test double behind omni::RobotIO: an ideal kinematic base (no
///        Bullet): the wheels turn exactly at their set points, the body
///        moves by forward kinematics, the followers and motor encoders count
///        what that motion gives them, the gyro reads the yaw rate plus a
///        constant bias. Time advances one period per waitForSample().
#pragma once

#include <cmath>
#include <vector>

#include "omni_core/angles.hpp"
#include "omni_core/presets.hpp"
#include "omni_host/host_config.hpp"
#include "omni_io/robot_io.hpp"

namespace omni_host_test {

inline omni::host::HostConfig hostConfig() {
  const std::string dir = OMNI_TEST_CONFIG_DIR;
  return omni::host::loadHostConfig(dir + "/robot.yaml", dir + "/control.yaml");
}

class FakeRobot : public omni::RobotIO {
 public:
  explicit FakeRobot(const omni::host::HostConfig& c)
      : cfg_(c), kin_(omni::presets::paperXBase(c.wheel_radius_m, c.wheel_distance_m)) {
    info_.backend = "fake";
    info_.sample_period_s = 0.01;
    info_.motor_counter_bits = c.motor_counter_bits;
    info_.follower_counter_bits = c.follower_counter_bits;
    info_.motor_counts_per_rev = c.motor_counts_per_wheel_rev;
    info_.follower_counts_per_rev = c.followers[0].counts_per_rev;
  }

  const omni::RobotInfo& info() const override { return info_; }
  void setWheelSpeeds(const std::array<double, omni::kNumWheels>& sp) override {
    setpoints_ = sp;
    sent.push_back(sp);
  }
  bool waitForSample(omni::SensorSample& out, double) override {
    if (silent) return false;
    const double dt = info_.sample_period_s;
    t_s += dt + gap_s;
    gap_s = 0.0;
    omni::WheelVector<4> w;
    for (int i = 0; i < 4; ++i) w[i] = stuck ? 0.0 : setpoints_[i];
    omni::Twist2 v = kin_.forward(w);
    v.vx_m_s += push.vx_m_s;
    v.vy_m_s += push.vy_m_s;
    v.wz_rad_s += push.wz_rad_s;
    if (blocked) v = omni::Twist2{};  // against a wall: the body stays, the wheels slip
    // Body-frame displacement over the step (first order is enough here).
    const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
    pose.x_m += (c * v.vx_m_s - s * v.vy_m_s) * dt;
    pose.y_m += (s * v.vx_m_s + c * v.vy_m_s) * dt;
    pose.yaw_rad = omni::wrapToPi(pose.yaw_rad + v.wz_rad_s * dt);
    for (int k = 0; k < 3; ++k) {
      const auto& f = cfg_.followers[k];
      const double vx = v.vx_m_s - v.wz_rad_s * f.position_m.y();
      const double vy = v.vy_m_s + v.wz_rad_s * f.position_m.x();
      const double travel = (vx * f.rolling_direction.x() + vy * f.rolling_direction.y()) * dt;
      follower_counts_[k] += travel / (omni::kPi * f.wheel_diameter_m) * f.counts_per_rev;
    }
    const omni::WheelVector<4> wheel = kin_.inverse(v);
    for (int i = 0; i < 4; ++i) {
      motor_angle_[i] += wheel[i] * dt;
      out.wheel_speed_rad_s[i] = blocked ? setpoints_[i] : wheel[i];
      out.motor_counts[i] = static_cast<std::uint32_t>(static_cast<std::int64_t>(
          std::floor(motor_angle_[i] / omni::kTwoPi * cfg_.motor_counts_per_wheel_rev)));
    }
    const std::uint32_t mask = (1u << cfg_.follower_counter_bits) - 1u;
    for (int k = 0; k < 3; ++k) {
      const double jitter = (jitter_counts != 0 && (seq_ % 2 == 0)) ? jitter_counts : 0;
      out.follower_counts[k] = static_cast<std::uint32_t>(static_cast<std::int64_t>(
                                   std::floor(follower_counts_[k] + jitter))) &
                               mask;
    }
    out.stamp_s = t_s;
    out.sequence = seq_++;
    out.imu_valid = !(link.mcu_faults & 0x40u);  // imu_missing: no new IMU reading
    out.imu.gyro_rad_s = {0.0, 0.0, v.wz_rad_s + gyro_bias_rad_s};
    out.imu.accel_m_s2 = {0.0, 0.0, 9.81};
    out.imu.mag_tesla = {2e-5, 0.0, -4e-5};
    return true;
  }
  omni::LinkStatus status() const override { return link; }
  /// What status() reports (e.g. an injected mcu_faults word).
  omni::LinkStatus link{};

  /// Knocks the robot by (dx, dy) in the world frame (followers see it).
  void knock(double dx_m, double dy_m) {
    const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
    const double bx = c * dx_m + s * dy_m, by = -s * dx_m + c * dy_m;  // body frame
    pose.x_m += dx_m;
    pose.y_m += dy_m;
    for (int k = 0; k < 3; ++k) {
      const auto& f = cfg_.followers[k];
      follower_counts_[k] += (bx * f.rolling_direction.x() + by * f.rolling_direction.y()) /
                             (omni::kPi * f.wheel_diameter_m) * f.counts_per_rev;
    }
  }

  // Test controls and observations.
  double t_s = 0.0;       ///< robot clock [s]
  double gap_s = 0.0;     ///< extra time before the next sample (an outage) [s]
  bool silent = false;    ///< waitForSample() times out
  bool stuck = false;     ///< the wheels do not turn (set points ignored)
  bool blocked = false;   ///< the body does not move; the wheels turn at their set points
  omni::Twist2 push{};    ///< external body twist (a hand pushing)
  int jitter_counts = 0;  ///< follower counts toggle by this every other sample
  double gyro_bias_rad_s = 0.01;
  omni::Pose2 pose{};                       ///< true pose (odom frame = world here)
  std::vector<std::array<double, 4>> sent;  ///< every set point vector received

 private:
  omni::host::HostConfig cfg_;
  omni::RobotInfo info_;
  omni::OmniKinematics<4> kin_;
  std::array<double, 4> setpoints_{};
  std::array<double, 3> follower_counts_{};
  std::array<double, 4> motor_angle_{};
  std::uint32_t seq_ = 0;
};

}  // namespace omni_host_test
