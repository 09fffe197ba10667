// libFuzzer target: the calibration file (omni_calibration's parseCalibration)
// against the host of the shipped robot.yaml and control.yaml. Any text either
// gives a Calibration or a config::ConfigError; an accepted file, written
// again by formatCalibration and read again, gives the same values.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_util.hpp"
#include "omni_calibration/calibration.hpp"
#include "omni_config/config_error.hpp"

using namespace omni;

namespace {

const host::HostConfig& shippedHost() {
  static const host::HostConfig h = host::parseHostConfig(
      fuzz::shipped("robot.yaml"), "robot.yaml", fuzz::shipped("control.yaml"), "control.yaml");
  return h;
}

bool same(const host::Estimate& a, const host::Estimate& b) {
  return a.value == b.value && a.sigma == b.sigma;
}

/// Every value the file holds (not `file`, which names where it was read).
bool sameValues(const host::Calibration& a, const host::Calibration& b) {
  bool ok = a.created_utc == b.created_utc && a.robot_file == b.robot_file &&
            a.backend == b.backend && a.measurements == b.measurements &&
            same(a.gyro_z_scale, b.gyro_z_scale) && same(a.accel_roll_rad, b.accel_roll_rad) &&
            same(a.accel_pitch_rad, b.accel_pitch_rad) && a.mag_calibrated == b.mag_calibrated &&
            a.mag_soft_iron == b.mag_soft_iron && a.mag_soft_iron_sigma == b.mag_soft_iron_sigma &&
            a.residual_position_rms_m == b.residual_position_rms_m &&
            a.residual_heading_rms_rad == b.residual_heading_rms_rad &&
            a.routine_duration_s == b.routine_duration_s &&
            a.validation_duration_s == b.validation_duration_s &&
            a.umbmark_before_m == b.umbmark_before_m && a.umbmark_after_m == b.umbmark_after_m;
  for (std::size_t i = 0; i < a.mag_hard_iron_t.size(); ++i) {
    ok = ok && same(a.mag_hard_iron_t[i], b.mag_hard_iron_t[i]);
  }
  for (std::size_t i = 0; i < a.followers.size(); ++i) {
    const host::FollowerCalibration& fa = a.followers[i];
    const host::FollowerCalibration& fb = b.followers[i];
    ok = ok && same(fa.diameter_m, fb.diameter_m) && same(fa.direction_rad, fb.direction_rad) &&
         same(fa.lever_arm_m, fb.lever_arm_m);
    const FollowerEncoderGeometry& na = a.nominal_followers[i];
    const FollowerEncoderGeometry& nb = b.nominal_followers[i];
    ok = ok && na.position_m == nb.position_m && na.rolling_direction == nb.rolling_direction &&
         na.wheel_diameter_m == nb.wheel_diameter_m && na.counts_per_rev == nb.counts_per_rev;
  }
  return ok;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  host::Calibration c;
  try {
    c = host::parseCalibration(text, "calibration.yaml", shippedHost());
  } catch (const config::ConfigError&) {
    return 0;
  } catch (const std::exception& e) {
    fuzz::unexpected(e.what());
  }
  try {
    const host::Calibration again =
        host::parseCalibration(host::formatCalibration(c), "again.yaml", shippedHost());
    fuzz::check(sameValues(c, again), "formatted and read again, the same values");
  } catch (const std::exception& e) {
    fuzz::unexpected(e.what());  // accepted once, refused when written again
  }
  return 0;
}
