/// @file test_sensors.cpp
/// @brief Encoders against ground truth on `ideal` (with follower counter
///        wrap-around), IMU noise statistics on `realistic` against the
///        configured values (within 10 %), seeded determinism, and no heap
///        allocation in the step loop (memory flat over long runs).
#include <gtest/gtest.h>

#include <LinearMath/btAlignedAllocator.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <vector>

#include "omni_core/angles.hpp"
#include "sim_test_util.hpp"

// ---- allocation counting: C++ new and Bullet's btAlignedAlloc ------------
namespace {
std::atomic<long> g_allocations{0};
void* countingAlloc(size_t size) {
  ++g_allocations;
  return std::malloc(size);
}
void countingFree(void* p) { std::free(p); }
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace omni {
namespace sim {
namespace test {
namespace {

// On `ideal` the raw counters, unwrapped by the host, equal the quantized
// truth: motor counts = floor(angle * cpr / 2 pi) exactly; follower counts
// within one count of travel / (pi D) * cpr. A 25 s circle moves follower 1
// by ~10 m, past its 16-bit wrap at 2^16 / 2000 * pi * 0.058 m = 5.97 m.
TEST(SimSensors, EncoderCountsAgreeWithGroundTruthOnIdeal) {
  const SimConfig cfg = load("ideal");
  const auto k = kinematics(cfg);
  SimRobot robot(cfg, 3);
  EXPECT_EQ(robot.info().motor_counter_bits, 32);
  EXPECT_EQ(robot.info().follower_counter_bits, 16);
  robot.resetPose(Pose2{0.0, -0.5, 0.0});
  std::array<Unwrapper, 4> motor{Unwrapper(32), Unwrapper(32), Unwrapper(32), Unwrapper(32)};
  std::array<Unwrapper, 3> follower{Unwrapper(16), Unwrapper(16), Unwrapper(16)};
  const double mcpr = robot.info().motor_counts_per_rev;
  bool wrapped = false;
  double worst_follower_counts = 0.0;
  auto on = [&](const SensorSample& s) {
    const GroundTruth g = robot.groundTruth();
    for (int i = 0; i < 4; ++i) {
      const long long c = motor[i].update(s.motor_counts[i]);
      ASSERT_EQ(c, static_cast<long long>(std::floor(g.wheel_angle_rad[i] * mcpr / kTwoPi)));
    }
    for (int j = 0; j < 3; ++j) {
      const auto& f = cfg.followers.followers[j];
      const long long c = follower[j].update(s.follower_counts[j]);
      if (std::abs(c) > 32768) wrapped = true;
      const double expected =
          g.follower_travel_m[j] / (kPi * f.wheel_diameter_m) * f.counts_per_rev;
      worst_follower_counts = std::max(worst_follower_counts, std::abs(c - expected));
    }
  };
  const Twist2 t{0.3, 0.0, 0.6};
  ramp(robot, k, Twist2{}, t, 0.5, on);
  drive(robot, k, t, 25.0, on);
  EXPECT_TRUE(wrapped) << "follower counter never wrapped";
  EXPECT_LE(worst_follower_counts, 1.0);
  // Independent check of a follower: pure translation along +x with yaw 0
  // moves follower 1 (rolling +x) by exactly the chassis displacement.
  SimRobot straight(cfg, 3);
  straight.resetPose(Pose2{-0.8, 0.0, 0.0});
  const double x0 = straight.groundTruth().pose.x_m;
  ramp(straight, k, Twist2{}, Twist2{0.3, 0, 0}, 0.5);
  drive(straight, k, Twist2{0.3, 0, 0}, 2.0);
  ramp(straight, k, Twist2{0.3, 0, 0}, Twist2{}, 0.5);
  drive(straight, k, Twist2{}, 0.2);
  const GroundTruth g = straight.groundTruth();
  EXPECT_NEAR(g.follower_travel_m[0], g.pose.x_m - x0, 1e-4);
}

/// Sigma of white noise from first differences (immune to slow bias drift):
/// var(x[n] - x[n-1]) = 2 sigma^2.
double diffSigma(const std::vector<double>& x) {
  double s = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) s += (x[i] - x[i - 1]) * (x[i] - x[i - 1]);
  return std::sqrt(s / (2.0 * (x.size() - 1)));
}

// Robot at rest on `realistic`, 60 s = 6000 IMU readings per axis; the
// estimator's own relative error is ~1/sqrt(2 * 6000) ~ 1 %, so 10 % is a
// real check of the configured densities (sigma = density * sqrt(rate)). The
// physics at rest contributes far less (checked on `ideal`).
TEST(SimSensors, ImuNoiseStatisticsMatchTheRealisticProfileWithin10Percent) {
  const SimConfig cfg = load("realistic");
  SimRobot robot(cfg, 11);
  std::array<std::vector<double>, 3> gyro, accel, mag;
  SensorSample s;
  for (int n = 0; n < 6000; ++n) {
    robot.waitForSample(s, 1.0);
    ASSERT_TRUE(s.imu_valid);
    for (int a = 0; a < 3; ++a) {
      gyro[a].push_back(s.imu.gyro_rad_s[a]);
      accel[a].push_back(s.imu.accel_m_s2[a]);
      mag[a].push_back(s.imu.mag_tesla[a]);
    }
  }
  const double f = cfg.imu.rate_hz;
  const double sg = cfg.noise.gyro_noise_density_rad_s_sqrt_hz * std::sqrt(f);
  const double sa = cfg.noise.accel_noise_density_m_s2_sqrt_hz * std::sqrt(f);
  const double sm = cfg.noise.mag_noise_t;
  for (int a = 0; a < 3; ++a) {
    std::printf("axis %d: gyro %.3e (cfg %.3e) accel %.3e (cfg %.3e) mag %.3e (cfg %.3e)\n", a,
                diffSigma(gyro[a]), sg, diffSigma(accel[a]), sa, diffSigma(mag[a]), sm);
    EXPECT_NEAR(diffSigma(gyro[a]), sg, 0.1 * sg);
    EXPECT_NEAR(diffSigma(accel[a]), sa, 0.1 * sa);
    EXPECT_NEAR(diffSigma(mag[a]), sm, 0.1 * sm);
  }
  // Gravity on +z (REP-145), within the configured bias bound plus noise.
  double mean_z = 0.0;
  for (double v : accel[2]) mean_z += v / accel[2].size();
  EXPECT_NEAR(mean_z, cfg.simulation.gravity_m_s2, cfg.noise.accel_bias_initial_max_m_s2[2] + 0.01);

  // The same at rest on `ideal`: physics alone is far below those sigmas.
  SimRobot quiet(load("ideal"), 11);
  std::vector<double> gz, ax;
  for (int n = 0; n < 500; ++n) {
    quiet.waitForSample(s, 1.0);
    gz.push_back(s.imu.gyro_rad_s[2]);
    ax.push_back(s.imu.accel_m_s2[0]);
  }
  EXPECT_LT(diffSigma(gz), 0.01 * sg);
  EXPECT_LT(diffSigma(ax), 0.01 * sa);
}

std::vector<SensorSample> record(std::uint64_t seed, std::vector<GroundTruth>* truth) {
  const SimConfig cfg = load("realistic");
  const auto k = kinematics(cfg);
  SimRobot robot(cfg, seed);
  std::vector<SensorSample> out;
  auto on = [&](const SensorSample& s) {
    out.push_back(s);
    if (truth != nullptr) truth->push_back(robot.groundTruth());
  };
  ramp(robot, k, Twist2{}, Twist2{0.3, 0.1, 0.5}, 0.5, on);
  drive(robot, k, Twist2{0.3, 0.1, 0.5}, 2.0, on);
  ramp(robot, k, Twist2{0.3, 0.1, 0.5}, Twist2{-0.2, 0.2, -1.0}, 1.0, on);
  drive(robot, k, Twist2{-0.2, 0.2, -1.0}, 1.5, on);
  return out;
}

bool sameBits(double a, double b) {
  std::uint64_t ua = 0, ub = 0;
  std::memcpy(&ua, &a, sizeof a);
  std::memcpy(&ub, &b, sizeof b);
  return ua == ub;
}

bool identical(const SensorSample& a, const SensorSample& b) {
  bool same = a.sequence == b.sequence && sameBits(a.stamp_s, b.stamp_s) &&
              a.motor_counts == b.motor_counts && a.follower_counts == b.follower_counts &&
              a.imu_valid == b.imu_valid;
  for (int i = 0; i < 4; ++i)
    same = same && sameBits(a.wheel_speed_rad_s[i], b.wheel_speed_rad_s[i]);
  for (int j = 0; j < 3; ++j) {
    same = same && sameBits(a.imu.accel_m_s2[j], b.imu.accel_m_s2[j]) &&
           sameBits(a.imu.gyro_rad_s[j], b.imu.gyro_rad_s[j]) &&
           sameBits(a.imu.mag_tesla[j], b.imu.mag_tesla[j]);
  }
  return same;
}

// Same seed: every sample and the ground-truth trajectory bit for bit; a
// different seed: the IMU and follower readings differ.
TEST(SimSensors, SameSeedGivesIdenticalRunsDifferentSeedsDiffer) {
  std::vector<GroundTruth> ta, tb;
  const auto a = record(42, &ta);
  const auto b = record(42, &tb);
  const auto c = record(43, nullptr);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(identical(a[i], b[i])) << "sample " << i;
    ASSERT_TRUE(sameBits(ta[i].pose.x_m, tb[i].pose.x_m) &&
                sameBits(ta[i].pose.y_m, tb[i].pose.y_m) &&
                sameBits(ta[i].pose.yaw_rad, tb[i].pose.yaw_rad))
        << "truth " << i;
  }
  int differing = 0, follower_differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!identical(a[i], c[i])) ++differing;
    if (a[i].follower_counts != c[i].follower_counts) ++follower_differing;
  }
  EXPECT_GT(differing, static_cast<int>(a.size()) / 2);
  EXPECT_GT(follower_differing, 0);
}

// Memory flat: Bullet's work arrays grow to their high-water mark during the
// first simulated minute of a route (a handful of allocations, printed);
// repeating the route for a second minute (60 000 physics steps, contacts
// appearing and leaving) must perform no heap allocation at all, neither by
// new nor through Bullet's allocator. (omni_sim_bench also reports RSS over
// a 10-minute run.)
TEST(SimSensors, StepLoopDoesNotAllocate) {
  btAlignedAllocSetCustom(countingAlloc, countingFree);
  {
    const SimConfig cfg = load("realistic");
    const auto k = kinematics(cfg);
    SimRobot robot(cfg, 5);
    robot.resetPose(Pose2{0.0, -0.5, 0.0});
    ramp(robot, k, Twist2{}, Twist2{0.3, 0, 0.6}, 0.5);
    drive(robot, k, Twist2{0.3, 0, 0.6}, 2.0);
    SensorSample s;
    const Twist2 t1{0.3, 0, 0.6}, t2{0.0, 0.0, -1.0};
    auto minute = [&]() {
      const long before = g_allocations.load();
      for (int n = 0; n < 6000; ++n) {
        robot.setWheelSpeeds(wheelsFor(k, (n / 500) % 2 ? t2 : t1));
        robot.waitForSample(s, 1.0);
      }
      return g_allocations.load() - before;
    };
    const long first = minute();
    const long second = minute();
    std::printf("allocations: first simulated minute %ld, second %ld\n", first, second);
    const GroundTruth g = robot.groundTruth();
    EXPECT_EQ(second, 0);
    EXPECT_GT(g.sim_time_s, 120.0);
  }
}

TEST(SimSensors, NonFiniteSetPointStopsTheWheelsAndIsReported) {
  const SimConfig cfg = load("ideal");
  const auto k = kinematics(cfg);
  SimRobot robot(cfg, 1);
  drive(robot, k, Twist2{0.0, 0.0, 1.0}, 1.0);
  robot.setWheelSpeeds({1.0, NAN, 1.0, 1.0});
  EXPECT_FALSE(robot.status().message.empty());
  SensorSample s;
  for (int n = 0; n < 100; ++n) robot.waitForSample(s, 1.0);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(robot.groundTruth().wheel_speed_rad_s[i], 0.0, 0.05);
}

// resetPose places the robot at rest; realtime pacing follows the wall clock.
TEST(SimSensors, ResetPoseAndRealtimePacing) {
  const SimConfig cfg = load("ideal");
  SimRobot robot(cfg, 1);
  robot.resetPose(Pose2{0.5, -0.3, 1.0});
  SensorSample s;
  for (int n = 0; n < 20; ++n) robot.waitForSample(s, 1.0);
  const GroundTruth g = robot.groundTruth();
  EXPECT_NEAR(g.pose.x_m, 0.5, 1e-4);
  EXPECT_NEAR(g.pose.y_m, -0.3, 1e-4);
  EXPECT_NEAR(g.pose.yaw_rad, 1.0, 1e-4);
  robot.setPacing(true);
  const auto t0 = std::chrono::steady_clock::now();
  for (int n = 0; n < 20; ++n) ASSERT_TRUE(robot.waitForSample(s, 1.0));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(wall, 0.19);
  EXPECT_LT(wall, 0.5);
  EXPECT_EQ(robot.status().samples_received, 40u);
}

}  // namespace
}  // namespace test
}  // namespace sim
}  // namespace omni
