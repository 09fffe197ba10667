// The calibration routine and fit (omni_calibration/calibration_routine.hpp,
// calibration_fit.hpp) on the simulated robot: the replay is the drive loop's
// own estimator, a host that believes wrong follower and gyro values is
// corrected to the plant's true ones within 3 sigma, and UMBmark's E_max,syst
// falls accordingly. Hand-derived numbers for E_max,syst and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "omni_core/angles.hpp"
#include "omni_host/backend.hpp"
#include "omni_calibration/calibration.hpp"
#include "omni_calibration/calibration_fit.hpp"
#include "omni_calibration/calibration_routine.hpp"
#include "omni_host/host_config.hpp"

namespace omni {
namespace host {
namespace {

const std::string kConfig = OMNI_TEST_CONFIG_DIR;

HostConfig nominalHost() {
  return loadHostConfig(kConfig + "/robot.yaml", kConfig + "/control.yaml");
}

struct SimSession {
  Backend backend;
  Pose2 frame{-0.5, -0.5, 0.0};
  explicit SimSession(std::uint64_t seed, const std::string& noise = "realistic") {
    BackendOptions o;
    o.kind = host::BackendKind::Sim;
    o.robot_yaml = kConfig + "/robot.yaml";
    o.noise = noise;
    o.seed = seed;
    backend = openBackend(o);
    backend.sim->resetPose(frame);
  }
  Measurer truth() {
    return [this](const MeasurementRequest&) {
      return relativePose(frame, backend.sim->groundTruth().pose);
    };
  }
};

RoutineResult calibrationRun(SimSession& s, const HostConfig& host) {
  const std::vector<CalibrationLeg> legs = calibrationLegs(RoutineConfig{});
  return runCalibrationLegs(host, *s.backend.io, legs, Pose2{}, 1, static_cast<int>(legs.size()),
                            s.truth(), {});
}

TEST(CalibrationRoutine, StaysInsideTheSideSquareAndFitsThreeMinutes) {
  SimSession s(11);
  const RoutineResult r = calibrationRun(s, nominalHost());
  ASSERT_FALSE(r.aborted);
  EXPECT_LE(r.duration_s, 180.0);  // the budget of robot time
  EXPECT_EQ(r.record.points.size(), calibrationLegs(RoutineConfig{}).size() + 1);
  EXPECT_EQ(r.record.spins.size(), 6u);
  EXPECT_EQ(r.squares.size(), 2u);
  for (const MeasuredPose& p : r.record.points) {
    EXPECT_GT(p.pose.x_m, -0.05);
    EXPECT_LT(p.pose.x_m, 1.05);
    EXPECT_GT(p.pose.y_m, -0.05);
    EXPECT_LT(p.pose.y_m, 1.05);
  }
}

// The fit's replay makes exactly the drive loop's estimator calls: with
// robot.yaml's values it reproduces, at every measured pose, the estimate the
// drive loop had there.
TEST(CalibrationFit, ReplayIsTheDriveLoopsEstimator) {
  SimSession s(12);
  const HostConfig host = nominalHost();
  const RoutineResult r = calibrationRun(s, host);
  const std::vector<SegmentResidual> res = replayResiduals(host, r.record);
  ASSERT_EQ(res.size() + 1, r.record.points.size());
  for (std::size_t j = 0; j < res.size(); ++j) {
    const Pose2& m = r.record.points[j + 1].pose;
    const Pose2& e = r.estimates[j + 1];
    EXPECT_NEAR(res[j].dx_m, m.x_m - e.x_m, 1e-12) << j;
    EXPECT_NEAR(res[j].dy_m, m.y_m - e.y_m, 1e-12) << j;
    EXPECT_NEAR(res[j].dyaw_rad, angleDifference(m.yaw_rad, e.yaw_rad), 1e-12) << j;
  }
}

double zScore(double estimate, double sigma, double truth) { return (estimate - truth) / sigma; }

// The host believes a robot.yaml that is wrong by what a real build gets
// wrong: follower 1 1 % too small, follower 2 turned by 1 deg, follower 3's
// lever arm 3 mm short, the gyro's scale taken as 1.02. The fit must land on
// the plant's values (the simulator's truth) within 3 sigma and shrink
// UMBmark's E_max,syst at least tenfold.
TEST(CalibrationFit, RecoversWhatTheHostBelievesWrong) {
  SimSession s(13);
  const SimSensorTruth truth = s.backend.sim->sensorTruth();
  const HostConfig plant = nominalHost();
  HostConfig wrong = plant;
  FollowerCalibration f0 = observableFollower(wrong.followers[0]);
  f0.diameter_m.value *= 0.99;
  FollowerCalibration f1 = observableFollower(wrong.followers[1]);
  f1.direction_rad.value += degToRad(1.0);
  FollowerCalibration f2 = observableFollower(wrong.followers[2]);
  f2.lever_arm_m.value -= 0.003;
  wrong.followers[0] = calibratedFollower(wrong.followers[0], f0);
  wrong.followers[1] = calibratedFollower(wrong.followers[1], f1);
  wrong.followers[2] = calibratedFollower(wrong.followers[2], f2);
  wrong.estimator.followers = wrong.followers;
  wrong.estimator.gyro_z_scale = 1.02;

  const RoutineResult run = calibrationRun(s, wrong);
  const FitResult fit = fitCalibration(wrong, run.record);
  EXPECT_TRUE(fit.converged);
  for (int k = 0; k < 3; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const SimFollowerTruth& t = truth.followers[ku];
    FollowerEncoderGeometry g = plant.followers[ku];
    g.position_m = {t.position_m[0], t.position_m[1]};
    g.rolling_direction = {t.rolling_direction[0], t.rolling_direction[1]};
    g.wheel_diameter_m = t.effective_diameter_m;
    const FollowerCalibration tv = observableFollower(g);
    const FollowerCalibration& e = fit.calibration.followers[ku];
    EXPECT_LT(std::abs(zScore(e.diameter_m.value, e.diameter_m.sigma, tv.diameter_m.value)), 3.0)
        << "follower " << k << " diameter " << e.diameter_m.value << " true "
        << tv.diameter_m.value;
    EXPECT_LT(
        std::abs(zScore(e.direction_rad.value, e.direction_rad.sigma, tv.direction_rad.value)), 3.0)
        << "follower " << k;
    EXPECT_LT(std::abs(zScore(e.lever_arm_m.value, e.lever_arm_m.sigma, tv.lever_arm_m.value)), 3.0)
        << "follower " << k;
    // and the uncertainties are small against the errors put in
    EXPECT_LT(e.diameter_m.sigma, 0.001 * g.wheel_diameter_m);
    EXPECT_LT(e.direction_rad.sigma, degToRad(0.1));
    EXPECT_LT(e.lever_arm_m.sigma, 0.001);
  }
  const Estimate& gs = fit.calibration.gyro_z_scale;
  EXPECT_LT(std::abs(zScore(gs.value, gs.sigma, truth.gyro_matrix[8])), 3.0) << gs.value;
  EXPECT_LT(gs.sigma, 5e-4);

  HostConfig calibrated = wrong;
  applyCalibration(fit.calibration, calibrated);
  const double before = umbmarkEmaxSyst(run.squares);
  const std::vector<CalibrationLeg> check = validationLegs(RoutineConfig{});
  const RoutineResult after_run =
      runCalibrationLegs(calibrated, *s.backend.io, check, run.final_pose, 1, 2, s.truth(), {});
  const double after = umbmarkEmaxSyst(after_run.squares);
  EXPECT_GT(before, 0.03);  // 2 % of gyro scale over the squares' turns: centimetres
  EXPECT_LT(after, before / 10.0) << "before " << before << " after " << after;
}

// Apparent roll 2 deg and pitch -1 deg at rest, with white noise of 0.03
// m/s^2 per axis (the MPU-9250's at 100 Hz): the reading is
// g (-sin p, sin r cos p, cos r cos p), whose roll and pitch come back within
// 3 sigma, and sigma is the noise over sqrt(n) through the formulas.
TEST(CalibrationFit, AccelerometerLevelIsTheStandstillReading) {
  CalibrationRecord rec;
  const double r = degToRad(2.0);
  const double p = degToRad(-1.0);
  const double g = 9.80665;
  const double noise = 0.03;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, noise);
  const int count = 400;
  for (int i = 0; i < count; ++i) {
    RecordedSample s;
    s.stamp_s = 0.01 * i;
    s.imu_valid = true;
    s.imu.accel_m_s2 = {-g * std::sin(p) + n(rng), g * std::sin(r) * std::cos(p) + n(rng),
                        g * std::cos(r) * std::cos(p) + n(rng)};
    rec.samples.push_back(s);
  }
  rec.standstill = SampleRange{0, static_cast<std::size_t>(count - 1)};
  Calibration c;
  fitAccelerometerLevel(rec, c);
  const double sigma = noise / g / std::sqrt(count);  // small-angle: one axis over g
  EXPECT_NEAR(c.accel_roll_rad.sigma, sigma, 0.1 * sigma);
  EXPECT_NEAR(c.accel_pitch_rad.sigma, sigma, 0.1 * sigma);
  EXPECT_NEAR(c.accel_roll_rad.value, r, 3.0 * c.accel_roll_rad.sigma);
  EXPECT_NEAR(c.accel_pitch_rad.value, p, 3.0 * c.accel_pitch_rad.sigma);
  rec.standstill = SampleRange{0, 5};
  EXPECT_THROW(fitAccelerometerLevel(rec, c), std::invalid_argument);
}

// A level spin through a field of 38 uT with hard iron (8, -5) uT and soft
// iron [[1.04, 0.02], [0.02, 0.97]], 0.6 uT noise: the centre comes back
// within 3 sigma, and the corrected readings lie on a circle (every heading
// right to 0.5 deg after removing the constant offset).
TEST(CalibrationFit, MagnetometerEllipseGivesHardAndSoftIron) {
  CalibrationRecord rec;
  const double b = 38e-6;
  const Eigen::Vector2d hard(8e-6, -5e-6);
  Eigen::Matrix2d soft;
  soft << 1.04, 0.02, 0.02, 0.97;
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n(0.0, 0.6e-6);
  const int count = 942;  // 1.5 turns at 1 rad/s, 100 Hz
  std::vector<double> yaw;
  for (int i = 0; i < count; ++i) {
    const double psi = 0.01 * i;
    yaw.push_back(psi);
    const Eigen::Vector2d body(b * std::cos(-psi), b * std::sin(-psi));
    const Eigen::Vector2d m = soft * body + hard;
    RecordedSample s;
    s.imu_valid = true;
    s.imu.mag_tesla = {m.x() + n(rng), m.y() + n(rng), 23e-6};
    rec.samples.push_back(s);
  }
  rec.spins.push_back(SampleRange{0, static_cast<std::size_t>(count - 1)});
  Calibration c;
  double rms = 0.0;
  EXPECT_EQ(fitMagnetometer(rec, c, &rms), static_cast<std::size_t>(count));
  ASSERT_TRUE(c.mag_calibrated);
  EXPECT_NEAR(c.mag_hard_iron_t[0].value, hard.x(), 3.0 * c.mag_hard_iron_t[0].sigma);
  EXPECT_NEAR(c.mag_hard_iron_t[1].value, hard.y(), 3.0 * c.mag_hard_iron_t[1].sigma);
  EXPECT_LT(c.mag_hard_iron_t[0].sigma, 0.1e-6);
  EXPECT_NEAR(rms, 0.6e-6, 0.1e-6);
  Eigen::Matrix2d w;
  w << c.mag_soft_iron[0], c.mag_soft_iron[1], c.mag_soft_iron[2], c.mag_soft_iron[3];
  // Heading errors against the true yaw, less their mean (the constant
  // offset the compass's start alignment removes): corrected, they are the
  // noise alone (0.6 / 38 rad rms); raw, hard and soft iron add degrees.
  auto spread = [&](bool corrected) {
    std::vector<double> err;
    double sx = 0.0, sy = 0.0;
    for (int i = 0; i < count; ++i) {
      const auto& raw = rec.samples[static_cast<std::size_t>(i)].imu.mag_tesla;
      Eigen::Vector2d v(raw[0], raw[1]);
      if (corrected) {
        v = w * (v - Eigen::Vector2d(c.mag_hard_iron_t[0].value, c.mag_hard_iron_t[1].value));
      }
      const double heading = std::atan2(-v.y(), v.x());  // the body sees the field turn back
      err.push_back(angleDifference(heading, yaw[static_cast<std::size_t>(i)]));
      sx += std::cos(err.back());
      sy += std::sin(err.back());
    }
    const double mean = std::atan2(sy, sx);
    double ss = 0.0;
    for (double e : err) ss += std::pow(angleDifference(e, mean), 2);
    return std::sqrt(ss / count);
  };
  // A symmetric distortion is undone by its own inverse, area kept:
  // S = soft^-1 sqrt(det soft), each element within 3 sigma.
  const Eigen::Matrix2d expected = soft.inverse() * std::sqrt(soft.determinant());
  for (int k = 0; k < 4; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    EXPECT_GT(c.mag_soft_iron_sigma[ku], 0.0);
    EXPECT_LT(c.mag_soft_iron_sigma[ku], 0.01);
    EXPECT_NEAR(c.mag_soft_iron[ku], expected(k / 2, k % 2), 3.0 * c.mag_soft_iron_sigma[ku]) << k;
  }
  EXPECT_LT(spread(true), 1.1 * 0.6e-6 / b);
  EXPECT_GT(spread(false), degToRad(5.0));
  rec.spins = {SampleRange{0, 20}};
  Calibration none;
  EXPECT_EQ(fitMagnetometer(rec, none), 21u);
  EXPECT_FALSE(none.mag_calibrated);
}

TEST(CalibrationFit, RefusesTooFewOrDisorderedMeasurements) {
  CalibrationRecord rec;
  rec.samples.resize(10);
  rec.points = {MeasuredPose{0, {}}, MeasuredPose{5, {}}};
  try {
    fitCalibration(nominalHost(), rec);
    FAIL() << "two poses accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 4"), std::string::npos) << e.what();
  }
  rec.points = {MeasuredPose{0, {}}, MeasuredPose{5, {}}, MeasuredPose{4, {}}, MeasuredPose{9, {}}};
  try {
    fitCalibration(nominalHost(), rec);
    FAIL() << "disordered poses accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("measured pose 2"), std::string::npos) << e.what();
  }
}

// Borenstein's measure by hand: clockwise errors (3, 4) and (5, 0) mm have
// their centroid at (4, 2) mm, 4.472 mm from the origin; counter-clockwise
// (0, -1) mm is 1 mm; E_max,syst = 4.472 mm.
TEST(Umbmark, EmaxSystIsTheLargerCentroidDistance) {
  const std::vector<SquareRun> runs{{SquareDirection::kClockwise, 0.003, 0.004},
                                    {SquareDirection::kClockwise, 0.005, 0.0},
                                    {SquareDirection::kCounterClockwise, 0.0, -0.001}};
  EXPECT_NEAR(umbmarkEmaxSyst(runs), std::hypot(0.004, 0.002), 1e-15);
  EXPECT_THROW(umbmarkEmaxSyst({{SquareDirection::kClockwise, 0.0, 0.0}}), std::invalid_argument);
}

TEST(CalibrationRoutine, RefusesBadGeometryByName) {
  RoutineConfig c;
  c.side_m = 0.1;
  try {
    calibrationLegs(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("side_m"), std::string::npos) << e.what();
  }
  c = RoutineConfig{};
  c.straight_repeats = 0;
  EXPECT_THROW(calibrationLegs(c), std::invalid_argument);
}

}  // namespace
}  // namespace host
}  // namespace omni
