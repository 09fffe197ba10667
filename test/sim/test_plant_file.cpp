/// @file test_plant_file.cpp
/// @brief One robot, many runs (docs/simulator.md, "The plant file"): the
///        systematic terms a seed draws, written as robot.yaml's drawn:
///        section, read back exactly; a plant built from them is the
///        seed-drawn plant bit for bit (the draws are a stream of their
///        own), and with another seed the same robot with other noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "omni_sim/plant.hpp"
#include "sim_test_util.hpp"

namespace omni {
namespace sim {
namespace test {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// robot.yaml plus the drawn: section of `seed` under `profile`, as a file,
/// loaded back with `run_profile`.
SimConfig plantFileConfig(std::uint64_t seed, const std::string& profile,
                          const std::string& run_profile) {
  const std::string path =
      testing::TempDir() + "/sim_plant_" + std::to_string(seed) + "_" + profile + ".yaml";
  std::ofstream(path) << readText(robotYaml()) << "\n"
                      << config::formatDrawnSection(drawSystematicTerms(load(profile), seed));
  return loadPlantConfig(path, robotYaml(), run_profile);
}

bool sameBits(double a, double b) {
  std::uint64_t ua = 0, ub = 0;
  std::memcpy(&ua, &a, sizeof a);
  std::memcpy(&ub, &b, sizeof b);
  return ua == ub;
}

template <std::size_t N>
bool sameBits(const std::array<double, N>& a, const std::array<double, N>& b) {
  bool same = true;
  for (std::size_t i = 0; i < N; ++i) same = same && sameBits(a[i], b[i]);
  return same;
}

bool sameTruth(const SensorTruth& a, const SensorTruth& b) {
  bool same =
      sameBits(a.gyro_matrix, b.gyro_matrix) &&
      sameBits(a.gyro_nonlinearity_rel_fs, b.gyro_nonlinearity_rel_fs) &&
      sameBits(a.gyro_full_scale_rad_s, b.gyro_full_scale_rad_s) &&
      sameBits(a.gyro_bias_initial_rad_s, b.gyro_bias_initial_rad_s) &&
      sameBits(a.accel_matrix, b.accel_matrix) && sameBits(a.accel_bias_m_s2, b.accel_bias_m_s2) &&
      sameBits(a.mag_hard_iron_t, b.mag_hard_iron_t) && sameBits(a.mag_soft_iron, b.mag_soft_iron);
  for (std::size_t k = 0; k < a.followers.size(); ++k) {
    const FollowerTruth& fa = a.followers[k];
    const FollowerTruth& fb = b.followers[k];
    same = same && sameBits(fa.position_m, fb.position_m) &&
           sameBits(fa.rolling_direction, fb.rolling_direction) &&
           sameBits(fa.diameter_m, fb.diameter_m) && sameBits(fa.slip_mean_rel, fb.slip_mean_rel);
  }
  return same;
}

bool sameSample(const SensorSample& a, const SensorSample& b) {
  return a.motor_counts == b.motor_counts && a.follower_counts == b.follower_counts &&
         sameBits(a.imu.gyro_rad_s, b.imu.gyro_rad_s) &&
         sameBits(a.imu.accel_m_s2, b.imu.accel_m_s2) &&
         sameBits(a.imu.mag_tesla, b.imu.mag_tesla) && a.imu_valid == b.imu_valid;
}

/// 3 s of a driven curve (1 s ramp up, 1 s steady, 1 s down): every sample,
/// and the final true pose.
std::vector<SensorSample> record(const SimConfig& c, std::uint64_t seed, Pose2* end = nullptr) {
  SimRobot robot(c, seed);
  const auto k = kinematics(c);
  std::vector<SensorSample> out;
  auto keep = [&](const SensorSample& s) { out.push_back(s); };
  const Twist2 curve{0.3, 0.1, 0.8};
  ramp(robot, k, Twist2{}, curve, 1.0, keep);
  drive(robot, k, curve, 1.0, keep);
  ramp(robot, k, curve, Twist2{}, 1.0, keep);
  if (end != nullptr) *end = robot.groundTruth().pose;
  return out;
}

// %.17g reads back as the same double: the file is the drawn robot exactly.
TEST(PlantFile, DrawnSectionReadsBackExactly) {
  const config::DrawnSpec d = drawSystematicTerms(load("realistic"), 7);
  const SimConfig c = plantFileConfig(7, "realistic", "realistic");
  ASSERT_TRUE(c.drawn.has_value());
  const config::DrawnSpec& r = *c.drawn;
  EXPECT_TRUE(sameBits(r.gyro_sensitivity, d.gyro_sensitivity));
  EXPECT_TRUE(sameBits(r.gyro_nonlinearity_rel_fs, d.gyro_nonlinearity_rel_fs));
  EXPECT_TRUE(sameBits(r.gyro_bias_initial_rad_s, d.gyro_bias_initial_rad_s));
  EXPECT_TRUE(sameBits(r.accel_sensitivity, d.accel_sensitivity));
  EXPECT_TRUE(sameBits(r.accel_bias_m_s2, d.accel_bias_m_s2));
  EXPECT_TRUE(sameBits(r.mag_hard_iron_t, d.mag_hard_iron_t));
  EXPECT_TRUE(sameBits(r.mag_soft_iron, d.mag_soft_iron));
  for (std::size_t k = 0; k < kNumFollowers; ++k) {
    EXPECT_TRUE(sameBits(r.followers[k].position_m, d.followers[k].position_m)) << k;
    EXPECT_TRUE(sameBits(r.followers[k].rolling_direction, d.followers[k].rolling_direction)) << k;
    EXPECT_TRUE(sameBits(r.followers[k].diameter_m, d.followers[k].diameter_m)) << k;
    EXPECT_TRUE(sameBits(r.followers[k].slip_mean_rel, d.followers[k].slip_mean_rel)) << k;
  }
  // Not the nominal robot: realistic draws every term.
  EXPECT_NE(d.gyro_sensitivity[8], 1.0);
  EXPECT_NE(d.followers[0].diameter_m, c.followers.followers[0].wheel_diameter_m);
  EXPECT_NE(d.gyro_bias_initial_rad_s[2], 0.0);
}

// The plant of the file with seed S is the plant seed S draws, bit for bit:
// same terms, every sample and the end pose identical.
TEST(PlantFile, SameSeedOnThePlantFileIsTheSeedDrawnRunBitForBit) {
  const SimConfig drawn = load("realistic");
  const SimConfig file = plantFileConfig(7, "realistic", "realistic");
  EXPECT_FALSE(drawn.drawn.has_value());
  EXPECT_TRUE(sameTruth(Plant(drawn, 7).sensorTruth(), Plant(file, 7).sensorTruth()));
  Pose2 end_drawn, end_file;
  const auto a = record(drawn, 7, &end_drawn);
  const auto b = record(file, 7, &end_file);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(sameSample(a[i], b[i])) << "sample " << i;
  EXPECT_TRUE(sameBits(end_drawn.x_m, end_file.x_m) && sameBits(end_drawn.y_m, end_file.y_m) &&
              sameBits(end_drawn.yaw_rad, end_file.yaw_rad));
  EXPECT_GT(end_drawn.x_m, 0.1);  // it did drive
}

// Another seed on the same file: the same robot (the file's terms, not seed
// 8's), other noise (the IMU readings differ).
TEST(PlantFile, AnotherSeedIsTheSameRobotWithOtherNoise) {
  const SimConfig file = plantFileConfig(7, "realistic", "realistic");
  const SensorTruth t7 = Plant(file, 7).sensorTruth();
  const SensorTruth t8 = Plant(file, 8).sensorTruth();
  EXPECT_TRUE(sameTruth(t7, t8));
  EXPECT_FALSE(sameTruth(Plant(load("realistic"), 8).sensorTruth(), t7));  // seed 8's own robot
  const auto a = record(file, 7);
  const auto b = record(file, 8);
  ASSERT_EQ(a.size(), b.size());
  int differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differing += sameSample(a[i], b[i]) ? 0 : 1;
  EXPECT_GT(differing, static_cast<int>(a.size()) / 2);
}

// The file's terms are the robot whatever the run's profile: on `ideal` the
// drawn sensitivity, biases and diameters stay, only the noise is gone.
TEST(PlantFile, TheRunProfileGivesOnlyTheNoise) {
  const SimConfig file = plantFileConfig(7, "realistic", "ideal");
  const SensorTruth t = Plant(file, 3).sensorTruth();
  EXPECT_TRUE(sameTruth(t, Plant(load("realistic"), 7).sensorTruth()));
  // Ideal noise: two seeds give the same samples on the same robot.
  const auto a = record(file, 3);
  const auto b = record(file, 4);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(sameSample(a[i], b[i])) << "sample " << i;
  // At rest the z gyro reads the file's bias plus its nonlinearity at w = 0,
  // n FS 1.5 (0 - 1/3) (no white noise, no random walk on ideal), to the
  // firmware's quantization: one LSB is 1/131 deg/s = 1.33e-4 rad/s.
  SimRobot robot(file, 3);
  const auto k = kinematics(file);
  SensorSample last;
  drive(robot, k, Twist2{}, 0.5, [&](const SensorSample& s) {
    if (s.imu_valid) last = s;
  });
  const config::DrawnSpec& d = *file.drawn;
  const double at_rest_rad_s =
      d.gyro_bias_initial_rad_s[2] - 0.5 * d.gyro_nonlinearity_rel_fs[2] * gyroFullScaleRadS();
  EXPECT_NEAR(last.imu.gyro_rad_s[2], at_rest_rad_s, 1.4e-4);
  EXPECT_GT(std::abs(at_rest_rad_s), 1e-3);  // a term the test can see
}

}  // namespace
}  // namespace test
}  // namespace sim
}  // namespace omni
