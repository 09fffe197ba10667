#include "calibration_truth.hpp"

#include <Eigen/Core>

#include "omni_core/imu_attitude.hpp"

namespace omni {
namespace cli {

host::Calibration calibrationFromTruth(const host::SimSensorTruth& t,
                                       const host::HostConfig& nominal) {
  host::Calibration c = host::nominalCalibration(nominal);
  for (int k = 0; k < kNumFollowers; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const host::SimFollowerTruth& f = t.followers[ku];
    FollowerEncoderGeometry g = nominal.followers[ku];
    g.position_m = {f.position_m[0], f.position_m[1]};
    g.rolling_direction = {f.rolling_direction[0], f.rolling_direction[1]};
    g.wheel_diameter_m = f.effective_diameter_m;
    c.followers[ku] = host::observableFollower(g);
  }
  c.gyro_z_scale.value = t.gyro_matrix[8];
  // At rest on the level floor the accelerometer reads M_a (0, 0, g) + bias.
  const Eigen::Vector3d f(t.accel_matrix[2] * t.gravity_m_s2 + t.accel_bias_m_s2[0],
                          t.accel_matrix[5] * t.gravity_m_s2 + t.accel_bias_m_s2[1],
                          t.accel_matrix[8] * t.gravity_m_s2 + t.accel_bias_m_s2[2]);
  const TiltAngles level = tiltFromAccel(f);
  c.accel_roll_rad.value = level.roll_rad;
  c.accel_pitch_rad.value = level.pitch_rad;
  // A level spin sees the hard iron plus the soft iron's z column times the
  // vertical field as one offset.
  const double bz = t.magnetic_field_world_t[2];
  for (std::size_t k = 0; k < 2; ++k) {
    c.mag_hard_iron_t[k].value = t.mag_hard_iron_t[k] + t.mag_soft_iron[3 * k + 2] * bz;
  }
  c.mag_calibrated = true;
  return c;
}

std::vector<TruthRow> truthRows(const host::Calibration& c, const host::Calibration& t) {
  std::vector<TruthRow> rows;
  for (int k = 0; k < kNumFollowers; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const std::string p = "followers[" + std::to_string(k) + "].";
    const host::FollowerCalibration& e = c.followers[ku];
    const host::FollowerCalibration& tv = t.followers[ku];
    rows.push_back(
        {p + "diameter_m", "m", e.diameter_m.value, e.diameter_m.sigma, tv.diameter_m.value});
    rows.push_back({p + "direction_rad", "rad", e.direction_rad.value, e.direction_rad.sigma,
                    tv.direction_rad.value});
    rows.push_back(
        {p + "lever_arm_m", "m", e.lever_arm_m.value, e.lever_arm_m.sigma, tv.lever_arm_m.value});
  }
  rows.push_back(
      {"gyro_z_scale", "-", c.gyro_z_scale.value, c.gyro_z_scale.sigma, t.gyro_z_scale.value});
  rows.push_back({"accel_roll_rad", "rad", c.accel_roll_rad.value, c.accel_roll_rad.sigma,
                  t.accel_roll_rad.value});
  rows.push_back({"accel_pitch_rad", "rad", c.accel_pitch_rad.value, c.accel_pitch_rad.sigma,
                  t.accel_pitch_rad.value});
  if (c.mag_calibrated) {
    for (int k = 0; k < 2; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      rows.push_back({std::string("mag_hard_iron_t.") + (k == 0 ? "x" : "y"), "T",
                      c.mag_hard_iron_t[ku].value, c.mag_hard_iron_t[ku].sigma,
                      t.mag_hard_iron_t[ku].value});
    }
  }
  return rows;
}

}  // namespace cli
}  // namespace omni
