// omni_bench: Google Benchmark of omni_core's hot paths, and the same math
// with dynamic-size Eigen types for comparison (the ratio is reported in the
// issue notes). Run: make bench (or install/.../omni_bench).
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <array>
#include <cstdint>

#include "omni_core/follower_odometry.hpp"
#include "omni_core/heading_fusion.hpp"
#include "omni_core/kinematics.hpp"
#include "omni_core/limits.hpp"
#include "omni_core/motor_odometry.hpp"
#include "omni_core/paper/odometry.hpp"
#include "omni_core/pid.hpp"
#include "omni_core/pose_estimator.hpp"
#include "omni_core/position_controller.hpp"
#include "omni_core/presets.hpp"

namespace {
constexpr double kR = 0.05, kD = 0.24, kDenc = 0.2, kDiam = 0.058, kCpr = 2000.0;
constexpr double kDt = 0.01;

omni::PidConfig wheelPid() {
  omni::PidConfig c;
  c.gains = {0.8, 0.05, 0.0};
  c.output_min = -24.0;
  c.output_max = 24.0;
  return c;
}

/// Fake sensor stream: follower counters that advance as for a slow arc.
struct Stream {
  std::array<std::uint32_t, 3> raw{100, 200, 300};
  std::uint32_t tick = 0;
  void advance() {
    ++tick;
    raw[0] += 33;
    raw[1] += 7 + (tick & 1u);
    raw[2] += 5;
  }
};
}  // namespace

static void BM_InverseKinematics(benchmark::State& state) {
  const omni::OmniKinematics<4> kin(omni::presets::paperXBase(kR, kD));
  omni::Twist2 t{0.3, -0.2, 0.5};
  for (auto _ : state) {
    benchmark::DoNotOptimize(t);
    auto w = kin.inverse(t);
    benchmark::DoNotOptimize(w);
  }
}
BENCHMARK(BM_InverseKinematics);

static void BM_ForwardKinematics(benchmark::State& state) {
  const omni::OmniKinematics<4> kin(omni::presets::paperXBase(kR, kD));
  omni::WheelVector<4> w(1.0, 2.0, -3.0, 0.5);
  for (auto _ : state) {
    benchmark::DoNotOptimize(w);
    auto t = kin.forward(w);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_ForwardKinematics);

static void BM_FollowerOdometryUpdate(benchmark::State& state) {
  const omni::FollowerOdometry odo(omni::presets::paperFollowerLayout(kDenc, kDiam, kCpr));
  omni::Pose2 pose{};
  std::array<std::int64_t, 3> counts{33, 7, 5};
  for (auto _ : state) {
    benchmark::DoNotOptimize(counts);
    pose = omni::integrateExact(pose, odo.deltaFromCounts(counts));
    benchmark::DoNotOptimize(pose);
  }
}
BENCHMARK(BM_FollowerOdometryUpdate);

static void BM_MotorOdometryUpdate(benchmark::State& state) {
  const omni::OmniKinematics<4> kin(omni::presets::paperXBase(kR, kD));
  omni::MotorOdometry<4> odo(kin, 38400.0, 32);
  std::array<std::uint32_t, 4> raw{1, 2, 3, 4};
  omni::Pose2 pose{};
  for (auto _ : state) {
    raw[0] += 40;
    raw[1] += 41;
    raw[2] -= 40;
    raw[3] -= 39;
    pose = omni::integrateExact(pose, odo.update(raw));
    benchmark::DoNotOptimize(pose);
  }
}
BENCHMARK(BM_MotorOdometryUpdate);

static void BM_PaperOdometryUpdate(benchmark::State& state) {
  omni::paper::PaperOdometry odo{omni::paper::PaperOdometryConfig{}};
  std::array<std::int64_t, 3> counts{33, 7, 5};
  for (auto _ : state) {
    benchmark::DoNotOptimize(counts);
    auto p = odo.update(counts, 0.01);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_PaperOdometryUpdate);

static void BM_ComplementaryFusion(benchmark::State& state) {
  omni::ComplementaryHeadingFilter f(5.0);
  double abs_yaw = 3.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(abs_yaw);
    double y = f.step(0.001, kDt, abs_yaw);
    benchmark::DoNotOptimize(y);
  }
}
BENCHMARK(BM_ComplementaryFusion);

static void BM_PidUpdate(benchmark::State& state) {
  omni::Pid pid(wheelPid());
  double meas = 10.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(meas);
    double u = pid.update(15.7, meas, 0.001);
    benchmark::DoNotOptimize(u);
  }
}
BENCHMARK(BM_PidUpdate);

// Full control step: follower-encoder odometry + heading fusion + position
// PID (3 axes, rotated to the body) + IK + wheel-speed saturation + four
// wheel-speed PIDs.
static void BM_FullControlStep(benchmark::State& state) {
  omni::PoseEstimatorConfig ec;
  ec.followers = omni::presets::paperFollowerLayout(kDenc, kDiam, kCpr);
  ec.gyro_weight = 0.5;
  omni::PoseEstimator estimator(ec);
  omni::PositionController controller{omni::PositionControllerConfig{}};
  const omni::OmniKinematics<4> kin(omni::presets::paperXBase(kR, kD));
  std::array<omni::Pid, 4> wheel_pids{omni::Pid(wheelPid()), omni::Pid(wheelPid()),
                                      omni::Pid(wheelPid()), omni::Pid(wheelPid())};
  const omni::Pose2 target{1.2, -0.4, 0.3};
  const omni::WorldVelocity ff{0.1, 0.0, 0.0};
  Stream s;
  std::array<double, 4> volts{};
  for (auto _ : state) {
    s.advance();
    const omni::PoseEstimate est = estimator.update(s.raw, 0.01, 0.02, kDt);
    const omni::Twist2 cmd = controller.update(target, ff, est.pose, est.cos_yaw, est.sin_yaw, kDt);
    omni::WheelVector<4> w = kin.inverse(cmd);
    omni::saturateWheelSpeeds<4>(w, 20.0);
    for (int i = 0; i < 4; ++i) volts[i] = wheel_pids[i].update(w[i], 0.9 * w[i], 0.001);
    benchmark::DoNotOptimize(volts);
  }
}
BENCHMARK(BM_FullControlStep);

// ---- The same math with dynamic-size Eigen types (heap, runtime sizes) ----

static Eigen::MatrixXd dynamicIk() {
  const omni::OmniKinematics<4> kin(omni::presets::paperXBase(kR, kD));
  return Eigen::MatrixXd(kin.ikMatrix());
}

static void BM_Dynamic_InverseKinematics(benchmark::State& state) {
  const Eigen::MatrixXd j = dynamicIk();
  Eigen::VectorXd t(3);
  t << 0.3, -0.2, 0.5;
  for (auto _ : state) {
    benchmark::DoNotOptimize(t.data());
    Eigen::VectorXd w = j * t;
    benchmark::DoNotOptimize(w.data());
  }
}
BENCHMARK(BM_Dynamic_InverseKinematics);

static void BM_Dynamic_ForwardKinematics(benchmark::State& state) {
  const Eigen::MatrixXd j = dynamicIk();
  const Eigen::MatrixXd fk = (j.transpose() * j).inverse() * j.transpose();
  Eigen::VectorXd w(4);
  w << 1.0, 2.0, -3.0, 0.5;
  for (auto _ : state) {
    benchmark::DoNotOptimize(w.data());
    Eigen::VectorXd t = fk * w;
    benchmark::DoNotOptimize(t.data());
  }
}
BENCHMARK(BM_Dynamic_ForwardKinematics);

static void BM_Dynamic_FullControlStep(benchmark::State& state) {
  const omni::FollowerOdometry odo(omni::presets::paperFollowerLayout(kDenc, kDiam, kCpr));
  const Eigen::MatrixXd a_inv = Eigen::MatrixXd(odo.measurementMatrix()).inverse();
  const Eigen::MatrixXd j = dynamicIk();
  Eigen::VectorXd mpc(3);
  for (int k = 0; k < 3; ++k) mpc[k] = odo.metresPerCount(k);
  std::array<omni::EncoderTracker, 3> trackers{omni::EncoderTracker(kCpr, 16),
                                               omni::EncoderTracker(kCpr, 16),
                                               omni::EncoderTracker(kCpr, 16)};
  omni::ComplementaryHeadingFilter heading(30.0);
  omni::GyroBiasEstimator bias{omni::GyroBiasConfig{}};
  std::array<omni::Pid, 3> axis{omni::Pid(omni::PositionControllerConfig{}.x),
                                omni::Pid(omni::PositionControllerConfig{}.y),
                                omni::Pid(omni::PositionControllerConfig{}.yaw)};
  omni::TwistLimiter limiter{omni::TwistLimits{}};
  std::array<omni::Pid, 4> wheel_pids{omni::Pid(wheelPid()), omni::Pid(wheelPid()),
                                      omni::Pid(wheelPid()), omni::Pid(wheelPid())};
  Eigen::VectorXd pose = Eigen::VectorXd::Zero(3);
  const Eigen::VectorXd target = (Eigen::VectorXd(3) << 1.2, -0.4, 0.3).finished();
  Stream s;
  Eigen::VectorXd volts(4);
  for (auto _ : state) {
    s.advance();
    Eigen::VectorXd counts(3);
    for (int k = 0; k < 3; ++k) counts[k] = static_cast<double>(trackers[k].update(s.raw[k]));
    Eigen::VectorXd xi = a_inv * counts.cwiseProduct(mpc);
    bias.update(0.01, false, kDt);
    const double dyaw = 0.5 * xi[2] + 0.5 * bias.corrected(0.01) * kDt;
    const double yaw_before = heading.yaw_rad();
    const double yaw_after = heading.step(dyaw, kDt, 0.02);
    double a, b;
    omni::arcCoefficients(xi[2], a, b);
    Eigen::MatrixXd v(2, 2);
    v << a, -b, b, a;
    Eigen::MatrixXd rot = Eigen::Rotation2Dd(yaw_before).toRotationMatrix();
    Eigen::VectorXd step = rot * (v * xi.head(2));
    pose.head(2) += step;
    pose[2] = yaw_after;
    Eigen::VectorXd u(3);
    u[0] = 0.1 + axis[0].update(target[0], pose[0], kDt);
    u[1] = axis[1].update(target[1], pose[1], kDt);
    u[2] = axis[2].update(target[2], pose[2], kDt);
    Eigen::VectorXd body = rot.transpose() * u.head(2);
    const omni::Twist2 cmd = limiter.limit({body[0], body[1], u[2]}, kDt);
    Eigen::VectorXd tw(3);
    tw << cmd.vx_m_s, cmd.vy_m_s, cmd.wz_rad_s;
    Eigen::VectorXd w = j * tw;
    const double peak = w.cwiseAbs().maxCoeff();
    if (peak > 20.0) w *= 20.0 / peak;
    for (int i = 0; i < 4; ++i) volts[i] = wheel_pids[i].update(w[i], 0.9 * w[i], 0.001);
    benchmark::DoNotOptimize(volts.data());
  }
}
BENCHMARK(BM_Dynamic_FullControlStep);

BENCHMARK_MAIN();
