// The calibration file (omni_calibration/calibration.hpp): its text round-trips
// exactly, the nominal calibration changes nothing, a calibrated follower,
// gyro scale and accelerometer level undo the systematic error they describe,
// and every bad file is refused naming the file, line and key.
#include "omni_calibration/calibration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <regex>
#include <string>

#include "fake_robot.hpp"
#include "omni_config/config_error.hpp"
#include "omni_core/angles.hpp"
#include "omni_core/pose_estimator.hpp"
#include "omni_host/base_controller.hpp"

using namespace omni;
using namespace omni::host;
using omni_host_test::hostConfig;

namespace {

void expectSame(const Estimate& a, const Estimate& b, const std::string& what) {
  EXPECT_EQ(a.value, b.value) << what;
  EXPECT_EQ(a.sigma, b.sigma) << what;
}

/// A calibration with every field drawn at random inside the accepted ranges,
/// at full double precision (so that a lossy number format would show).
Calibration randomCalibration(const HostConfig& host, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> pos(0.0, 1.0);
  const char* const texts[] = {"", "config/robot.yaml", "a path: with # and \"quotes\" \\ too",
                               "tab\there, newline\nthere", "ünïcode/robot.yaml"};
  std::uniform_int_distribution<int> pick(0, 4);
  Calibration c = nominalCalibration(host);
  c.created_utc = texts[pick(rng)];
  c.robot_file = texts[pick(rng)];
  c.backend = pick(rng) % 2 == 0 ? "sim" : "serial";
  c.measurements = texts[pick(rng)];
  for (int k = 0; k < 3; ++k) {
    FollowerCalibration& f = c.followers[k];
    f.diameter_m = {f.diameter_m.value * (1.0 + 0.15 * u(rng)), 1e-4 * pos(rng)};
    f.direction_rad = {f.direction_rad.value + degToRad(9.0) * u(rng), 1e-3 * pos(rng)};
    f.lever_arm_m = {f.lever_arm_m.value + 0.04 * u(rng), 1e-3 * pos(rng)};
  }
  c.gyro_z_scale = {1.0 + 0.3 * u(rng), 1e-3 * pos(rng)};
  c.accel_roll_rad = {0.4 * u(rng), 1e-3 * pos(rng)};
  c.accel_pitch_rad = {0.4 * u(rng), 1e-3 * pos(rng)};
  c.mag_calibrated = pick(rng) % 2 == 0;
  c.mag_hard_iron_t = {Estimate{5e-5 * u(rng), 1e-7 * pos(rng)},
                       Estimate{5e-5 * u(rng), 1e-7 * pos(rng)}};
  c.mag_soft_iron = {1.0 + 0.1 * u(rng), 0.05 * u(rng), 0.05 * u(rng), 1.0 + 0.1 * u(rng)};
  for (double& s : c.mag_soft_iron_sigma) s = 1e-3 * std::abs(u(rng));
  c.residual_position_rms_m = 1e-3 * pos(rng);
  c.residual_heading_rms_rad = 1e-3 * pos(rng);
  c.routine_duration_s = 180.0 * pos(rng);
  c.validation_duration_s = 120.0 * pos(rng);
  c.umbmark_before_m = 0.1 * pos(rng);
  c.umbmark_after_m = 0.01 * pos(rng);
  return c;
}

/// The error message of parsing `text` as bad.yaml against `host`.
std::string errorOf(const std::string& text, const HostConfig& host) {
  try {
    parseCalibration(text, "bad.yaml", host);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The raw follower counters a PoseEstimator reads, advanced by `steps`.
std::array<std::uint32_t, 3> counters(const std::array<std::int64_t, 3>& total) {
  std::array<std::uint32_t, 3> raw{};
  for (int k = 0; k < 3; ++k) raw[k] = static_cast<std::uint32_t>(total[k] & 0xffff);
  return raw;
}

}  // namespace

TEST(CalibrationFile, FormatThenParseIsExactOnRandomCalibrations) {
  const HostConfig host = hostConfig();
  std::mt19937_64 rng(20261215);
  for (int trial = 0; trial < 200; ++trial) {
    const Calibration c = randomCalibration(host, rng);
    const std::string text = formatCalibration(c);
    const Calibration r = parseCalibration(text, "round_trip.yaml", host);
    SCOPED_TRACE(text);
    EXPECT_EQ(r.file, "round_trip.yaml");
    EXPECT_EQ(r.created_utc, c.created_utc);
    EXPECT_EQ(r.robot_file, c.robot_file);
    EXPECT_EQ(r.backend, c.backend);
    EXPECT_EQ(r.measurements, c.measurements);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(r.nominal_followers[k].position_m, c.nominal_followers[k].position_m);
      EXPECT_EQ(r.nominal_followers[k].rolling_direction, c.nominal_followers[k].rolling_direction);
      EXPECT_EQ(r.nominal_followers[k].wheel_diameter_m, c.nominal_followers[k].wheel_diameter_m);
      EXPECT_EQ(r.nominal_followers[k].counts_per_rev, c.nominal_followers[k].counts_per_rev);
      expectSame(r.followers[k].diameter_m, c.followers[k].diameter_m, "diameter");
      expectSame(r.followers[k].direction_rad, c.followers[k].direction_rad, "direction");
      expectSame(r.followers[k].lever_arm_m, c.followers[k].lever_arm_m, "lever arm");
    }
    expectSame(r.gyro_z_scale, c.gyro_z_scale, "gyro_z_scale");
    expectSame(r.accel_roll_rad, c.accel_roll_rad, "roll");
    expectSame(r.accel_pitch_rad, c.accel_pitch_rad, "pitch");
    EXPECT_EQ(r.mag_calibrated, c.mag_calibrated);
    expectSame(r.mag_hard_iron_t[0], c.mag_hard_iron_t[0], "hard iron x");
    expectSame(r.mag_hard_iron_t[1], c.mag_hard_iron_t[1], "hard iron y");
    EXPECT_EQ(r.mag_soft_iron, c.mag_soft_iron);
    EXPECT_EQ(r.mag_soft_iron_sigma, c.mag_soft_iron_sigma);
    EXPECT_EQ(r.residual_position_rms_m, c.residual_position_rms_m);
    EXPECT_EQ(r.residual_heading_rms_rad, c.residual_heading_rms_rad);
    EXPECT_EQ(r.routine_duration_s, c.routine_duration_s);
    EXPECT_EQ(r.validation_duration_s, c.validation_duration_s);
    EXPECT_EQ(r.umbmark_before_m, c.umbmark_before_m);
    EXPECT_EQ(r.umbmark_after_m, c.umbmark_after_m);
    if (HasFailure()) return;
  }
}

TEST(CalibrationFile, TextNamesTheUnitsAndTheFormat) {
  const std::string text = formatCalibration(nominalCalibration(hostConfig()));
  for (const char* k :
       {"format: omni_robot calibration 1", "diameter_m: {value: 0.058, sigma: 0}",
        "direction_rad:", "lever_arm_m:", "gyro_z_scale:", "roll_rad:", "pitch_rad:",
        "hard_iron_x_t:", "residual_position_rms_m:", "umbmark_before_m:", "routine_duration_s:"}) {
    EXPECT_NE(text.find(k), std::string::npos) << k << "\n" << text;
  }
}

TEST(CalibrationFile, FormatRefusesACalibrationThatWouldNotReadBack) {
  const HostConfig host = hostConfig();
  Calibration c = nominalCalibration(host);
  c.gyro_z_scale.sigma = std::nan("");
  try {
    formatCalibration(c);
    FAIL() << "a NaN sigma was written";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'gyro_z_scale.sigma'"), std::string::npos)
        << e.what();
  }
  c = nominalCalibration(host);
  c.followers[2].diameter_m.value = 2.0 * 0.058;  // a diverged fit
  try {
    formatCalibration(c);
    FAIL() << "a diameter twice robot.yaml's was written";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'followers[2].diameter_m.value' = 0.116"),
              std::string::npos)
        << e.what();
  }
}

TEST(ApplyCalibration, NominalCalibrationChangesNothing) {
  const HostConfig host = hostConfig();
  HostConfig applied = host;
  applyCalibration(nominalCalibration(host), applied);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(applied.followers[k].position_m, host.followers[k].position_m);
    EXPECT_EQ(applied.followers[k].rolling_direction, host.followers[k].rolling_direction);
    EXPECT_EQ(applied.followers[k].wheel_diameter_m, host.followers[k].wheel_diameter_m);
  }
  EXPECT_EQ(applied.estimator.gyro_z_scale, 1.0);
  EXPECT_EQ(applied.magnetometer.soft_iron_matrix, host.magnetometer.soft_iron_matrix);
  EXPECT_EQ(applied.magnetometer.hard_iron_offset_tesla, host.magnetometer.hard_iron_offset_tesla);

  // A seeded random count and gyro sequence gives bit-identical odometry.
  PoseEstimatorConfig a = host.estimator, b = applied.estimator;
  a.gyro_weight = b.gyro_weight = 0.5;
  PoseEstimator ea(a), eb(b);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> step(-40, 40);
  std::normal_distribution<double> gyro(0.0, 0.5);
  std::array<std::int64_t, 3> total{};
  for (int i = 0; i < 2000; ++i) {
    for (auto& t : total) t += step(rng);
    const double gz = gyro(rng);
    const PoseEstimate pa = ea.update(counters(total), gz, std::nullopt, 0.01);
    const PoseEstimate pb = eb.update(counters(total), gz, std::nullopt, 0.01);
    ASSERT_EQ(pa.pose.x_m, pb.pose.x_m) << i;
    ASSERT_EQ(pa.pose.y_m, pb.pose.y_m) << i;
    ASSERT_EQ(pa.pose.yaw_rad, pb.pose.yaw_rad) << i;
  }
}

// A follower whose real diameter is 1 % larger than robot.yaml's 58 mm: its
// metres per count are pi * 58.58 mm / 2000. Driving 1 m along +x (follower 1
// rolls along +x, followers 2 and 3 along +-y see nothing) gives
// round(1 m / that) counts; with the calibration they map back to the distance
// those counts really are, 1 m to within half a count (0.046 mm).
TEST(ApplyCalibration, OnePercentLargerFollowerMapsAOneMetreRunBackToOneMetre) {
  const HostConfig host = hostConfig();
  ASSERT_EQ(host.followers[0].rolling_direction, Eigen::Vector2d(1.0, 0.0));
  Calibration c = nominalCalibration(host);
  c.followers[0].diameter_m.value = 1.01 * host.followers[0].wheel_diameter_m;
  HostConfig applied = host;
  applyCalibration(c, applied);

  const double true_m_per_count = kPi * 1.01 * 0.058 / 2000.0;
  const std::int64_t n = std::llround(1.0 / true_m_per_count);
  const FollowerOdometry calibrated(applied.estimator.followers);
  const FollowerOdometry nominal(host.estimator.followers);
  const BodyDelta d = calibrated.deltaFromCounts({n, 0, 0});
  EXPECT_NEAR(d.dx_m, static_cast<double>(n) * true_m_per_count, 1e-12);
  EXPECT_NEAR(d.dx_m, 1.0, 0.5 * true_m_per_count);
  EXPECT_NEAR(d.dy_m, 0.0, 1e-15);
  EXPECT_NEAR(d.dyaw_rad, 0.0, 1e-15);
  // Uncalibrated, the same counts read 1 % short.
  EXPECT_NEAR(nominal.deltaFromCounts({n, 0, 0}).dx_m, 1.0 / 1.01, 1e-4);
}

// Follower 1 (at (0, -0.2) m rolling +x: lever arm 0.2 m) really rolls 1 deg
// off +x and its contact is 3 mm further out (lever arm 0.203 m). The readings
// s = A_true xi of a diagonal translation and of a turn in place are inverted exactly by
// the calibrated odometry, not by robot.yaml's.
TEST(ApplyCalibration, DirectionAndLeverArmInvertTheTrueMotion) {
  const HostConfig host = hostConfig();
  Calibration c = nominalCalibration(host);
  EXPECT_DOUBLE_EQ(c.followers[0].lever_arm_m.value, 0.2);
  c.followers[0].direction_rad.value = degToRad(1.0);
  c.followers[0].lever_arm_m.value = 0.203;
  HostConfig applied = host;
  applyCalibration(c, applied);

  // The calibrated geometry by hand: u = (cos 1deg, sin 1deg), n = (u_y, -u_x),
  // p = (p_nom . u) u + 0.203 n with p_nom . u = -0.2 sin 1deg.
  const double s1 = std::sin(degToRad(1.0)), c1 = std::cos(degToRad(1.0));
  const Eigen::Vector2d p = -0.2 * s1 * Eigen::Vector2d(c1, s1) + 0.203 * Eigen::Vector2d(s1, -c1);
  EXPECT_NEAR((applied.followers[0].position_m - p).norm(), 0.0, 1e-15);
  const FollowerCalibration back = observableFollower(applied.followers[0]);
  EXPECT_NEAR(back.direction_rad.value, degToRad(1.0), 1e-15);
  EXPECT_NEAR(back.lever_arm_m.value, 0.203, 1e-15);

  // The true robot is the calibrated one: both motions invert exactly.
  const FollowerOdometry truth(applied.followers);
  const FollowerOdometry calibrated(applied.estimator.followers);
  const FollowerOdometry nominal(host.estimator.followers);
  for (const BodyDelta xi : {BodyDelta{1.0, 1.0, 0.0}, BodyDelta{0.0, 0.0, 1.0}}) {
    const Eigen::Vector3d s = truth.distancesFromDelta(xi);
    const BodyDelta d = calibrated.deltaFromDistances(s);
    EXPECT_NEAR(d.dx_m, xi.dx_m, 1e-12);
    EXPECT_NEAR(d.dy_m, xi.dy_m, 1e-12);
    EXPECT_NEAR(d.dyaw_rad, xi.dyaw_rad, 1e-12);
    const BodyDelta wrong = nominal.deltaFromDistances(s);
    EXPECT_GT(std::abs(wrong.dx_m - xi.dx_m) + std::abs(wrong.dy_m - xi.dy_m) +
                  std::abs(wrong.dyaw_rad - xi.dyaw_rad),
              1e-3);
  }
}

TEST(ApplyCalibration, CalibratedFollowerIsObservedBackExactly) {
  const HostConfig host = hostConfig();
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const Calibration c = randomCalibration(host, rng);
    for (int k = 0; k < 3; ++k) {
      const FollowerEncoderGeometry g = calibratedFollower(host.followers[k], c.followers[k]);
      const FollowerCalibration o = observableFollower(g);
      EXPECT_EQ(o.diameter_m.value, c.followers[k].diameter_m.value);
      EXPECT_NEAR(angleDifference(o.direction_rad.value, c.followers[k].direction_rad.value), 0.0,
                  1e-14);
      EXPECT_NEAR(o.lever_arm_m.value, c.followers[k].lever_arm_m.value, 1e-14);
      // The position along the rolling direction is robot.yaml's.
      EXPECT_NEAR(g.position_m.dot(g.rolling_direction),
                  host.followers[k].position_m.dot(g.rolling_direction), 1e-14);
    }
  }
}

// The gyro reads 3 % high: 1.03 rad/s for 1 s while the robot turns 1 rad.
TEST(ApplyCalibration, GyroScaleTurnsThreePercentHighReadingIntoTheTrueHeading) {
  HostConfig host = hostConfig();
  host.estimator.gyro_weight = 1.0;  // heading from the gyro alone
  Calibration c = nominalCalibration(host);
  c.gyro_z_scale.value = 1.03;
  HostConfig applied = host;
  applyCalibration(c, applied);
  EXPECT_EQ(applied.estimator.gyro_z_scale, 1.03);
  PoseEstimator calibrated(applied.estimator), nominal(host.estimator);
  std::array<std::int64_t, 3> total{};
  calibrated.update(counters(total), 0.0, std::nullopt, 0.0);
  nominal.update(counters(total), 0.0, std::nullopt, 0.0);
  double yaw = 0.0, yaw_nominal = 0.0;
  for (int i = 0; i < 100; ++i) {
    for (auto& t : total) t += 5;  // the followers move: not a standstill step
    yaw = calibrated.update(counters(total), 1.03, std::nullopt, 0.01).pose.yaw_rad;
    yaw_nominal = nominal.update(counters(total), 1.03, std::nullopt, 0.01).pose.yaw_rad;
  }
  EXPECT_NEAR(yaw, 1.0, 1e-9);
  EXPECT_NEAR(yaw_nominal, 1.03, 1e-9);
}

// The accelerometer reads an apparent roll of 2 deg on a level floor. The
// Earth field has a vertical component (23 uT down vs 38 uT horizontal), so
// a 2 deg tilt error leaks Z sin(2 deg) into the horizontal field: up to
// about 1.2 deg of heading. With accel_level the compass is exact.
TEST(ApplyCalibration, AccelLevelRemovesTheVerticalFieldFromTheHeading) {
  const HostConfig host = hostConfig();
  Calibration c = nominalCalibration(host);
  const double r0 = degToRad(2.0);
  c.accel_roll_rad.value = r0;
  HostConfig applied = host;
  applyCalibration(c, applied);
  EXPECT_EQ(applied.accel_level.roll_rad, r0);

  const Eigen::Matrix3d level = accelLevelCorrection(applied.accel_level);
  const Eigen::Vector3d at_rest(0.0, 9.81 * std::sin(r0), 9.81 * std::cos(r0));
  const TiltAngles t = tiltFromAccel(level * at_rest);
  EXPECT_NEAR(t.roll_rad, 0.0, 1e-15);
  EXPECT_NEAR(t.pitch_rad, 0.0, 1e-15);

  RobotInfo info;
  info.motor_counter_bits = host.motor_counter_bits;
  info.follower_counter_bits = host.follower_counter_bits;
  BaseController calibrated(applied, info), nominal(host, info);
  calibrated.reset(Pose2{});
  nominal.reset(Pose2{});
  // Magnetic north = true north (ENU +y): m_world = (0, H, -Z); level body at yaw psi.
  const Eigen::Vector3d m_world(0.0, 38e-6, -23e-6);
  double worst_nominal = 0.0;
  for (int i = 0; i < 12; ++i) {
    const double yaw = wrapToPi(degToRad(30.0 * i));
    const Eigen::Vector3d m_body =
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose() * m_world;
    SensorSample s;
    s.stamp_s = 0.01 * i;
    s.imu_valid = true;
    s.imu.accel_m_s2 = {at_rest.x(), at_rest.y(), at_rest.z()};
    s.imu.mag_tesla = {m_body.x(), m_body.y(), m_body.z()};
    // The compass yaw is relative to its first reading (yaw 0 here).
    const BaseState& st = calibrated.update(s);
    EXPECT_NEAR(angleDifference(st.compass_yaw_rad, yaw), 0.0, 1e-12) << i;
    EXPECT_NEAR(st.tilt.roll_rad, 0.0, 1e-15) << i;  // what imu/data reports
    EXPECT_NEAR(st.tilt.pitch_rad, 0.0, 1e-15) << i;
    worst_nominal =
        std::max(worst_nominal, std::abs(angleDifference(nominal.update(s).compass_yaw_rad, yaw)));
  }
  EXPECT_GT(worst_nominal, degToRad(0.5));  // what the level calibration removes
}

TEST(ApplyCalibration, MagnetometerTermsAreEmbeddedInTheCompass) {
  const HostConfig host = hostConfig();
  Calibration c = nominalCalibration(host);
  c.mag_calibrated = true;
  c.mag_hard_iron_t = {Estimate{2e-6, 0.0}, Estimate{-3e-6, 0.0}};
  c.mag_soft_iron = {1.1, 0.02, 0.02, 0.9};
  HostConfig applied = host;
  applyCalibration(c, applied);
  EXPECT_EQ(applied.magnetometer.hard_iron_offset_tesla, Eigen::Vector3d(2e-6, -3e-6, 0.0));
  Eigen::Matrix3d s;
  s << 1.1, 0.02, 0, 0.02, 0.9, 0, 0, 0, 1;
  EXPECT_EQ(applied.magnetometer.soft_iron_matrix, s);
  // Without spin data the terms are not used.
  c.mag_calibrated = false;
  HostConfig unused = host;
  applyCalibration(c, unused);
  EXPECT_EQ(unused.magnetometer.soft_iron_matrix, Eigen::Matrix3d::Identity());
}

TEST(ApplyCalibration, AppliedTwiceIsRefusedAsMismatched) {
  const HostConfig host = hostConfig();
  Calibration c = nominalCalibration(host);
  c.followers[1].diameter_m.value = 0.059;
  HostConfig applied = host;
  applyCalibration(c, applied);
  EXPECT_EQ(applied.calibration_file, "(built in)");
  try {
    applyCalibration(c, applied);
    FAIL() << "applied twice";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nominal_followers[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("calibrate again"), std::string::npos) << e.what();
  }
}

TEST(CalibrationFileErrors, EachBadFileNamesFileLineAndKey) {
  const HostConfig host = hostConfig();
  Calibration nominal = nominalCalibration(host);
  nominal.gyro_z_scale.value = 1.01;
  const std::string good = formatCalibration(nominal);
  ASSERT_NO_THROW(parseCalibration(good, "good.yaml", host));
  const std::regex at("^bad\\.yaml:[0-9]+:[0-9]+: key '");
  struct Case {
    const char* what;
    std::string text;
    const char* key;
    const char* says;
  };
  const std::string gyro = "gyro_z_scale: {value: 1.01, sigma: 0}\n";
  const Case cases[] = {
      {"missing key", replaced(good, gyro, ""), "key 'gyro_z_scale'", "missing"},
      {"missing nested key", replaced(good, "  pitch_rad: {value: 0, sigma: 0}\n", ""),
       "key 'accel_level.pitch_rad'", "missing"},
      {"unknown key", replaced(good, gyro, gyro + "gyro_scale: 1\n"), "key 'gyro_scale'",
       "unknown key"},
      {"unknown nested key", replaced(good, "{value: 1.01, sigma: 0}", "{value: 1.01, sigmaa: 0}"),
       "key 'gyro_z_scale.sigmaa'", "unknown key"},
      {"duplicate key", replaced(good, gyro, gyro + gyro), "key 'gyro_z_scale'", "given twice"},
      {"gyro scale out of range", replaced(good, "value: 1.01,", "value: 3,"),
       "key 'gyro_z_scale.value' = 3", "allowed [0.5, 2]"},
      {"negative sigma", replaced(good, "{value: 1.01, sigma: 0}", "{value: 1.01, sigma: -1}"),
       "key 'gyro_z_scale.sigma' = -1", "allowed"},
      {"diameter in mm", replaced(good, "diameter_m: {value: 0.058,", "diameter_m: {value: 58,"),
       "key 'followers[0].diameter_m.value' = 58", "allowed ["},
      {"direction 20 deg off",
       replaced(good, "direction_rad: {value: 0,", "direction_rad: {value: 0.35,"),
       "key 'followers[0].direction_rad.value' = 0.35", "within 0.17453"},
      {"lever arm 6 cm off",
       replaced(good, "lever_arm_m: {value: 0.2,", "lever_arm_m: {value: 0.26,"),
       "key 'followers[0].lever_arm_m.value' = 0.26", "allowed ["},
      {"level in degrees", replaced(good, "roll_rad: {value: 0,", "roll_rad: {value: 2,"),
       "key 'accel_level.roll_rad.value' = 2", "allowed [-0.5, 0.5]"},
      {"hard iron in uT", replaced(good, "hard_iron_x_t: {value: 0,", "hard_iron_x_t: {value: 20,"),
       "key 'magnetometer.hard_iron_x_t.value' = 20", "allowed [-0.01, 0.01]"},
      {"reflected soft iron", replaced(good, "soft_iron: [1, 0, 0, 1]", "soft_iron: [0, 1, 1, 0]"),
       "key 'magnetometer'", "determinant"},
      {"unknown backend", replaced(good, "backend: \"\"", "backend: tcp"), "key 'backend' = 'tcp'",
       "'sim', 'serial'"},
      {"format version", replaced(good, "calibration 1", "calibration 2"),
       "key 'format' = 'omni_robot calibration 2'", "omni_robot calibration 1"},
      {"not a number", replaced(good, "value: 1.01,", "value: fast,"),
       "key 'gyro_z_scale.value' = 'fast'", "expected a number"},
  };
  for (const Case& c : cases) {
    const std::string msg = errorOf(c.text, host);
    EXPECT_TRUE(std::regex_search(msg, at)) << c.what << ": " << msg;
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.what << ": " << msg;
    EXPECT_NE(msg.find(c.says), std::string::npos) << c.what << ": " << msg;
  }
}

TEST(CalibrationFileErrors, FileOfAnotherRobotIsRefusedNamingBothValues) {
  const HostConfig host = hostConfig();
  const std::string text = formatCalibration(nominalCalibration(host));
  HostConfig other = host;
  other.followers[2].wheel_diameter_m = 0.06;
  const std::string msg = errorOf(text, other);
  EXPECT_TRUE(std::regex_search(msg, std::regex("^bad\\.yaml:[0-9]+:[0-9]+: ")));
  EXPECT_NE(msg.find("key 'nominal_followers[2].wheel_diameter_m' = 0.058"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("mismatched file"), std::string::npos) << msg;
  EXPECT_NE(msg.find("has 0.06"), std::string::npos) << msg;
  EXPECT_NE(msg.find("calibrate again"), std::string::npos) << msg;

  other = host;
  other.followers[0].position_m.y() = -0.21;
  const std::string moved = errorOf(text, other);
  EXPECT_NE(moved.find("key 'nominal_followers[0].position_m' = -0.2"), std::string::npos) << moved;
  EXPECT_NE(moved.find("has -0.21"), std::string::npos) << moved;
}

TEST(CalibrationFileErrors, ApplyCalibrationFileNamesAMissingFileAndSkipsAnEmptyPath) {
  HostConfig host = hostConfig();
  const HostConfig before = host;
  applyCalibrationFile("", host);
  EXPECT_EQ(host.calibration_file, "");
  EXPECT_EQ(host.followers[0].position_m, before.followers[0].position_m);
  try {
    applyCalibrationFile("/nonexistent/calibration.yaml", host);
    FAIL() << "missing file accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/calibration.yaml"), std::string::npos);
  }
  const std::string path = testing::TempDir() + "/calibration_ok.yaml";
  Calibration c = nominalCalibration(host);
  c.gyro_z_scale.value = 0.98;
  {
    std::ofstream out(path);
    out << formatCalibration(c);
    ASSERT_TRUE(out.good());
  }
  applyCalibrationFile(path, host);
  EXPECT_EQ(host.calibration_file, path);
  EXPECT_EQ(host.estimator.gyro_z_scale, 0.98);
}
