/// @file calibration.cpp
/// @brief The calibration file (omni_calibration/calibration.hpp): its YAML text,
///        reading it through omni_config's one reader, and applying it.
#include "omni_calibration/calibration.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "omni_config/yaml_file.hpp"
#include "omni_core/angles.hpp"
#include "omni_core/imu_attitude.hpp"
#include "omni_core/pose_estimator.hpp"
#include "omni_core/validation.hpp"
#include "omni_host/base_controller.hpp"

namespace omni {
namespace host {

namespace {

using config::closed;
using config::ConfigError;
using config::Range;
using config::Section;

constexpr const char* kFormat = "omni_robot calibration 1";
constexpr double kInf = std::numeric_limits<double>::infinity();

// How far a calibrated value may lie from robot.yaml's. Wider than any
// real mounting error (the plants: diameters 1.5 %, contacts 3 mm and
// 1 deg off), narrow enough that a file of another robot, a unit mistake
// (mm for m, deg for rad) or a diverged fit is refused.
constexpr double kDiameterFraction = 0.20;            // +-20 % of the nominal diameter
constexpr double kDirectionRad = 10.0 * kPi / 180.0;  // +-10 deg of the nominal direction
constexpr double kLeverArmM = 0.05;                   // +-5 cm of the nominal lever arm
constexpr Range kGyroScale = closed(0.5, 2.0);        // as PoseEstimatorConfig::gyro_z_scale
constexpr Range kLevelRad = closed(-kMaxAccelLevelRad, kMaxAccelLevelRad);  // [rad]
constexpr Range kSigma = {0.0, Bound::kClosed, kInf, Bound::kOpen};         // finite, >= 0
constexpr Range kNonNegative = kSigma;
constexpr Range kHardIronT =
    closed(-TiltCompensatedCompass::kMaxHardIronTesla, TiltCompensatedCompass::kMaxHardIronTesla);

// ---- writing -------------------------------------------------------------------

/// Shortest text that reads back as the same double (std::to_chars).
std::string num(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  if (r.ec != std::errc()) throw std::runtime_error("omni: cannot format a number");
  return std::string(buf.data(), r.ptr);
}

/// A YAML double-quoted scalar: any text (paths with ':' or '#') reads back unchanged.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      static const char* const kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

/// Text for a comment line: control characters (a newline would end the comment) replaced.
std::string commentText(const std::string& s) {
  std::string out = s;
  for (char& ch : out) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) ch = '?';
  }
  return out.empty() ? "(none)" : out;
}

std::string estimate(const Estimate& e) {
  return "{value: " + num(e.value) + ", sigma: " + num(e.sigma) + "}";
}

// ---- reading -------------------------------------------------------------------

Estimate readEstimate(Section& parent, const std::string& k, const Range& value_range) {
  Section s = parent.section(k);
  s.allowOnly({"value", "sigma"});
  Estimate e;
  e.value = s.number("value", value_range);
  e.sigma = s.number("sigma", kSigma);
  s.finish();
  return e;
}

/// `key` of `s` at `k` does not lie within `half_width` of `nominal` on the circle.
[[noreturn]] void failAngle(const Section& s, const std::string& k, double value, double nominal,
                            double half_width, const std::string& what) {
  std::ostringstream allowed;
  allowed << "within " << num(half_width) << " rad of " << what << " " << num(nominal)
          << " rad, i.e. [" << num(nominal - half_width) << ", " << num(nominal + half_width)
          << "] modulo 2 pi";
  throw ConfigError(config::rangeMessage(config::where(s.file(), s.markOf(k)), s.key(k), num(value),
                                         allowed.str()));
}

/// Checks one number of the file's nominal geometry against robot.yaml's.
void requireSame(const Section& s, const std::string& k, double file_value, double robot_value,
                 const HostConfig& host) {
  if (file_value == robot_value) return;
  throw ConfigError(config::where(s.file(), s.markOf(k)) + ": key '" + s.key(k) +
                    "' = " + num(file_value) + ": mismatched file: " +
                    (host.robot_file.empty() ? std::string("the robot.yaml") : host.robot_file) +
                    " has " + num(robot_value) +
                    "; this calibration was made for another follower geometry: calibrate again "
                    "(omni calibrate) with the robot.yaml you run");
}

FollowerLayout readNominal(Section& root, const HostConfig& host) {
  std::vector<Section> list = root.list("nominal_followers", kNumFollowers, kNumFollowers);
  FollowerLayout nominal{};
  for (int k = 0; k < kNumFollowers; ++k) {
    Section& f = list[static_cast<std::size_t>(k)];
    f.allowOnly({"position_m", "rolling_direction", "wheel_diameter_m", "counts_per_rev"});
    const auto pos = f.numbers<2>("position_m");
    const auto dir = f.numbers<2>("rolling_direction");
    FollowerEncoderGeometry& g = nominal[k];
    g.position_m = {pos[0], pos[1]};
    g.rolling_direction = {dir[0], dir[1]};
    g.wheel_diameter_m = f.number("wheel_diameter_m");
    g.counts_per_rev = f.number("counts_per_rev");
    f.finish();
    const FollowerEncoderGeometry& r = host.followers[k];
    requireSame(f, "position_m", g.position_m.x(), r.position_m.x(), host);
    requireSame(f, "position_m", g.position_m.y(), r.position_m.y(), host);
    requireSame(f, "rolling_direction", g.rolling_direction.x(), r.rolling_direction.x(), host);
    requireSame(f, "rolling_direction", g.rolling_direction.y(), r.rolling_direction.y(), host);
    requireSame(f, "wheel_diameter_m", g.wheel_diameter_m, r.wheel_diameter_m, host);
    requireSame(f, "counts_per_rev", g.counts_per_rev, r.counts_per_rev, host);
  }
  return nominal;
}

FollowerCalibration readFollower(Section& f, const FollowerEncoderGeometry& nominal) {
  f.allowOnly({"diameter_m", "direction_rad", "lever_arm_m"});
  const FollowerCalibration nom = observableFollower(nominal);
  FollowerCalibration c;
  const double d = nom.diameter_m.value;
  c.diameter_m = readEstimate(
      f, "diameter_m",
      closed((1.0 - kDiameterFraction) * d, std::min(1.0, (1.0 + kDiameterFraction) * d)));
  c.direction_rad = readEstimate(f, "direction_rad", config::finite());
  if (!(std::abs(angleDifference(c.direction_rad.value, nom.direction_rad.value)) <=
        kDirectionRad)) {
    Section dir = f.section("direction_rad");
    failAngle(dir, "value", c.direction_rad.value, nom.direction_rad.value, kDirectionRad,
              "robot.yaml's rolling direction");
  }
  const double l = nom.lever_arm_m.value;
  c.lever_arm_m = readEstimate(f, "lever_arm_m", closed(l - kLeverArmM, l + kLeverArmM));
  f.finish();
  return c;
}

MagnetometerConfig magnetometerOf(const Calibration& c, const MagnetometerConfig& base) {
  MagnetometerConfig m = base;  // declination and the field threshold are not calibrated
  m.hard_iron_offset_tesla = {c.mag_hard_iron_t[0].value, c.mag_hard_iron_t[1].value, 0.0};
  m.soft_iron_matrix = Eigen::Matrix3d::Identity();
  m.soft_iron_matrix.topLeftCorner<2, 2>() << c.mag_soft_iron[0], c.mag_soft_iron[1],
      c.mag_soft_iron[2], c.mag_soft_iron[3];
  return m;
}

Calibration read(Section& root, const HostConfig& host) {
  root.allowOnly({"format", "created_utc", "robot_file", "backend", "measurements",
                  "nominal_followers", "followers", "gyro_z_scale", "accel_level", "magnetometer",
                  "fit", "validation"});
  const std::string format = root.text("format");
  if (format != kFormat) {
    throw ConfigError(config::rangeMessage(
        config::where(root.file(), root.markOf("format")), "format", "'" + format + "'",
        std::string("'") + kFormat + "' (the calibration file format this build reads)"));
  }
  Calibration c;
  c.file = root.file();
  c.created_utc = root.text("created_utc");
  c.robot_file = root.text("robot_file");
  c.backend = root.text("backend");
  if (!c.backend.empty() && c.backend != "sim" && c.backend != "serial") {
    throw ConfigError(config::rangeMessage(config::where(root.file(), root.markOf("backend")),
                                           "backend", "'" + c.backend + "'",
                                           "'sim', 'serial' or '' (built in code)"));
  }
  c.measurements = root.text("measurements");
  c.nominal_followers = readNominal(root, host);

  std::vector<Section> list = root.list("followers", kNumFollowers, kNumFollowers);
  for (int k = 0; k < kNumFollowers; ++k) {
    c.followers[k] = readFollower(list[static_cast<std::size_t>(k)], c.nominal_followers[k]);
  }
  root.validated([&] {
    FollowerLayout layout{};
    for (int k = 0; k < kNumFollowers; ++k)
      layout[k] = calibratedFollower(c.nominal_followers[k], c.followers[k]);
    return FollowerOdometry(layout), 0;
  });

  c.gyro_z_scale = readEstimate(root, "gyro_z_scale", kGyroScale);

  Section level = root.section("accel_level");
  level.allowOnly({"roll_rad", "pitch_rad"});
  c.accel_roll_rad = readEstimate(level, "roll_rad", kLevelRad);
  c.accel_pitch_rad = readEstimate(level, "pitch_rad", kLevelRad);
  level.finish();

  Section mag = root.section("magnetometer");
  mag.allowOnly({"calibrated", "hard_iron_x_t", "hard_iron_y_t", "soft_iron", "soft_iron_sigma"});
  c.mag_calibrated = mag.boolean("calibrated");
  c.mag_hard_iron_t[0] = readEstimate(mag, "hard_iron_x_t", kHardIronT);
  c.mag_hard_iron_t[1] = readEstimate(mag, "hard_iron_y_t", kHardIronT);
  c.mag_soft_iron = mag.numbers<4>("soft_iron");
  c.mag_soft_iron_sigma = mag.numbers<4>("soft_iron_sigma", kSigma);
  mag.finish();
  // The compass's own validation (det > 0, condition <= 100), not a second copy.
  mag.validated([&] { return TiltCompensatedCompass(magnetometerOf(c, MagnetometerConfig{})), 0; });

  Section fit = root.section("fit");
  fit.allowOnly({"residual_position_rms_m", "residual_heading_rms_rad"});
  c.residual_position_rms_m = fit.number("residual_position_rms_m", kNonNegative);
  c.residual_heading_rms_rad = fit.number("residual_heading_rms_rad", kNonNegative);
  fit.finish();

  Section val = root.section("validation");
  val.allowOnly(
      {"routine_duration_s", "validation_duration_s", "umbmark_before_m", "umbmark_after_m"});
  c.routine_duration_s = val.number("routine_duration_s", kNonNegative);
  c.validation_duration_s = val.number("validation_duration_s", kNonNegative);
  c.umbmark_before_m = val.number("umbmark_before_m", kNonNegative);
  c.umbmark_after_m = val.number("umbmark_after_m", kNonNegative);
  val.finish();
  root.finish();
  return c;
}

}  // namespace

Calibration nominalCalibration(const HostConfig& host) {
  Calibration c;
  c.robot_file = host.robot_file;
  c.nominal_followers = host.followers;
  for (int k = 0; k < kNumFollowers; ++k) c.followers[k] = observableFollower(host.followers[k]);
  return c;
}

FollowerEncoderGeometry calibratedFollower(const FollowerEncoderGeometry& nominal,
                                           const FollowerCalibration& c) {
  FollowerEncoderGeometry g = nominal;
  g.wheel_diameter_m = c.diameter_m.value;
  const FollowerCalibration nom = observableFollower(nominal);
  // A direction or lever arm equal to robot.yaml's keeps robot.yaml's exact
  // vectors: cos(atan2(1, 0)) is 6e-17, not 0, and the nominal calibration
  // must change nothing.
  if (c.direction_rad.value != nom.direction_rad.value) {
    g.rolling_direction = {std::cos(c.direction_rad.value), std::sin(c.direction_rad.value)};
  }
  if (c.direction_rad.value != nom.direction_rad.value ||
      c.lever_arm_m.value != nom.lever_arm_m.value) {
    // p = (p_nom . u) u + l n with n = (u_y, -u_x): (p x u)_z = l, and the
    // position along u (which no reading observes) is robot.yaml's.
    const Eigen::Vector2d& u = g.rolling_direction;
    const Eigen::Vector2d n(u.y(), -u.x());
    g.position_m = nominal.position_m.dot(u) * u + c.lever_arm_m.value * n;
  }
  return g;
}

FollowerCalibration observableFollower(const FollowerEncoderGeometry& geometry) {
  const Eigen::Vector2d& u = geometry.rolling_direction;
  const Eigen::Vector2d& p = geometry.position_m;
  FollowerCalibration c;
  c.diameter_m = {geometry.wheel_diameter_m, 0.0};
  c.direction_rad = {std::atan2(u.y(), u.x()), 0.0};
  c.lever_arm_m = {p.x() * u.y() - p.y() * u.x(), 0.0};
  return c;
}

std::string formatCalibration(const Calibration& c) {
  std::ostringstream o;
  o << "# omni_robot calibration file: the systematic errors of one robot's follower\n"
       "# encoders and IMU, each value with its 1-sigma uncertainty, the unit in the\n"
       "# key name (docs/calibration.md). Written by `omni calibrate`; read by\n"
       "# `omni run --calibration`, omni_driver's ~calibration_file and\n"
       "# `omni mcu-emulator --calibration`, which refuse it for a robot.yaml whose\n"
       "# follower geometry differs from nominal_followers below.\n"
    << "#   created:      " << commentText(c.created_utc) << "\n"
    << "#   robot file:   " << commentText(c.robot_file) << "\n"
    << "#   backend:      " << commentText(c.backend) << "\n"
    << "#   measurements: " << commentText(c.measurements) << "\n"
    << "#   UMBmark E_max,syst: " << num(c.umbmark_before_m) << " m before, "
    << num(c.umbmark_after_m) << " m after\n"
    << "format: " << kFormat << "\n"
    << "created_utc: " << quoted(c.created_utc) << "\n"
    << "robot_file: " << quoted(c.robot_file) << "\n"
    << "backend: " << quoted(c.backend) << "\n"
    << "measurements: " << quoted(c.measurements) << "\n"
    << "\n# robot.yaml's follower geometry the fit started from (base_link, REP-103)\n"
    << "nominal_followers:\n";
  for (const FollowerEncoderGeometry& f : c.nominal_followers) {
    o << "  - position_m: [" << num(f.position_m.x()) << ", " << num(f.position_m.y()) << "]\n"
      << "    rolling_direction: [" << num(f.rolling_direction.x()) << ", "
      << num(f.rolling_direction.y()) << "]\n"
      << "    wheel_diameter_m: " << num(f.wheel_diameter_m) << "\n"
      << "    counts_per_rev: " << num(f.counts_per_rev) << "\n";
  }
  o << "\n# What the data observe of each follower: effective diameter [m] (metres per\n"
       "# count = pi D / counts_per_rev), rolling direction atan2(u_y, u_x) [rad], lever\n"
       "# arm (p x u)_z [m]. The contact's position along u is robot.yaml's.\n"
    << "followers:\n";
  for (const FollowerCalibration& f : c.followers) {
    o << "  - diameter_m: " << estimate(f.diameter_m) << "\n"
      << "    direction_rad: " << estimate(f.direction_rad) << "\n"
      << "    lever_arm_m: " << estimate(f.lever_arm_m) << "\n";
  }
  o << "\n# z-gyro scale factor, measured rate / true rate [-]\n"
    << "gyro_z_scale: " << estimate(c.gyro_z_scale) << "\n"
    << "\n# accelerometer reading at rest on a level floor (ZYX Euler, FLU) [rad]\n"
    << "accel_level:\n"
    << "  roll_rad: " << estimate(c.accel_roll_rad) << "\n"
    << "  pitch_rad: " << estimate(c.accel_pitch_rad) << "\n"
    << "\n# horizontal hard iron b [T] and soft iron S (row-major 2x2, [-]): m = S (raw - b);\n"
       "# used only if calibrated (the vertical terms need a tilted robot)\n"
    << "magnetometer:\n"
    << "  calibrated: " << (c.mag_calibrated ? "true" : "false") << "\n"
    << "  hard_iron_x_t: " << estimate(c.mag_hard_iron_t[0]) << "\n"
    << "  hard_iron_y_t: " << estimate(c.mag_hard_iron_t[1]) << "\n"
    << "  soft_iron: [" << num(c.mag_soft_iron[0]) << ", " << num(c.mag_soft_iron[1]) << ", "
    << num(c.mag_soft_iron[2]) << ", " << num(c.mag_soft_iron[3]) << "]\n"
    << "  soft_iron_sigma: [" << num(c.mag_soft_iron_sigma[0]) << ", "
    << num(c.mag_soft_iron_sigma[1]) << ", " << num(c.mag_soft_iron_sigma[2]) << ", "
    << num(c.mag_soft_iron_sigma[3]) << "]\n"
    << "\n# RMS residuals of the fit at the measurement points\n"
    << "fit:\n"
    << "  residual_position_rms_m: " << num(c.residual_position_rms_m) << "\n"
    << "  residual_heading_rms_rad: " << num(c.residual_heading_rms_rad) << "\n"
    << "\n# robot time of the routine and of the UMBmark validation; E_max,syst (Borenstein:\n"
       "# the larger of the CW and CCW centroid distances) with robot.yaml's and these values\n"
    << "validation:\n"
    << "  routine_duration_s: " << num(c.routine_duration_s) << "\n"
    << "  validation_duration_s: " << num(c.validation_duration_s) << "\n"
    << "  umbmark_before_m: " << num(c.umbmark_before_m) << "\n"
    << "  umbmark_after_m: " << num(c.umbmark_after_m) << "\n";
  // Never write a file that would not read back: the text is parsed against
  // its own nominal geometry, so a NaN sigma or a diverged fit is refused here
  // (config::ConfigError naming the key), not when the robot next starts.
  HostConfig own;
  own.robot_file = c.robot_file;
  own.followers = c.nominal_followers;
  parseCalibration(o.str(), "(calibration being written)", own);
  return o.str();
}

Calibration loadCalibration(const std::string& path, const HostConfig& host) {
  Section root = Section::load(path);
  return read(root, host);
}

Calibration parseCalibration(const std::string& text, const std::string& name,
                             const HostConfig& host) {
  Section root = Section::parse(text, name);
  return read(root, host);
}

void applyCalibration(const Calibration& c, HostConfig& host) {
  for (int k = 0; k < kNumFollowers; ++k) {
    const FollowerEncoderGeometry& a = c.nominal_followers[k];
    const FollowerEncoderGeometry& b = host.followers[k];
    if (a.position_m != b.position_m || a.rolling_direction != b.rolling_direction ||
        a.wheel_diameter_m != b.wheel_diameter_m || a.counts_per_rev != b.counts_per_rev) {
      failParameter("nominal_followers[" + std::to_string(k) + "]",
                    "mismatched calibration: not the follower geometry of " + host.robot_file +
                        " (applied twice, or made for another robot.yaml); calibrate again");
    }
  }
  HostConfig out = host;
  for (int k = 0; k < kNumFollowers; ++k)
    out.followers[k] = calibratedFollower(host.followers[k], c.followers[k]);
  out.estimator.followers = out.followers;
  out.estimator.gyro_z_scale = c.gyro_z_scale.value;
  out.accel_level = TiltAngles{c.accel_roll_rad.value, c.accel_pitch_rad.value};
  if (c.mag_calibrated) out.magnetometer = magnetometerOf(c, host.magnetometer);
  out.calibration_file = c.file.empty() ? std::string("(built in)") : c.file;
  // The consumers' own validation: follower layout, gyro scale, compass terms.
  const PoseEstimator estimator(out.estimator);
  const TiltCompensatedCompass compass(out.magnetometer);
  accelLevelCorrection(out.accel_level);
  (void)estimator;
  (void)compass;
  host = std::move(out);
}

void applyCalibrationFile(const std::string& path, HostConfig& host) {
  if (path.empty()) return;
  const Calibration c = loadCalibration(path, host);
  try {
    applyCalibration(c, host);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

}  // namespace host
}  // namespace omni
