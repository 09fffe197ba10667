/// @file sim_test_util.hpp
/// @brief Helpers shared by the simulator tests: config loading, driving a
///        body twist through inverse kinematics, set-point ramps.
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "omni_core/kinematics.hpp"
#include "omni_core/presets.hpp"
#include "omni_sim/sim_config.hpp"
#include "omni_sim/sim_robot.hpp"

namespace omni {
namespace sim {
namespace test {

inline std::string configDir() { return OMNI_SIM_DEFAULT_CONFIG_DIR; }
inline std::string robotYaml() { return configDir() + "/robot.yaml"; }
inline SimConfig load(const std::string& profile) { return loadSimConfig(robotYaml(), profile); }

inline OmniKinematics<4> kinematics(const SimConfig& c) {
  return OmniKinematics<4>(presets::paperXBase(c.wheels.radius_m, c.wheels.distance_m));
}

inline std::array<double, 4> wheelsFor(const OmniKinematics<4>& k, const Twist2& t) {
  const auto w = k.inverse(t);
  return {w(0), w(1), w(2), w(3)};
}

inline Twist2 scale(const Twist2& t, double s) {
  return Twist2{t.vx_m_s * s, t.vy_m_s * s, t.wz_rad_s * s};
}

/// Commands `twist` for `seconds` (whole samples), every sample as a host
/// does (the firmware's 500 ms watchdog stops wheels left without set points).
template <typename OnSample>
void drive(SimRobot& robot, const OmniKinematics<4>& k, const Twist2& twist, double seconds,
           OnSample&& on_sample) {
  const int n = static_cast<int>(std::lround(seconds / robot.info().sample_period_s));
  SensorSample s;
  for (int i = 0; i < n; ++i) {
    robot.setWheelSpeeds(wheelsFor(k, twist));
    robot.waitForSample(s, 1.0);
    on_sample(s);
  }
}

inline void drive(SimRobot& robot, const OmniKinematics<4>& k, const Twist2& twist,
                  double seconds) {
  drive(robot, k, twist, seconds, [](const SensorSample&) {});
}

/// Linear ramp of the commanded twist from `from` to `to` over `seconds`.
template <typename OnSample>
void ramp(SimRobot& robot, const OmniKinematics<4>& k, const Twist2& from, const Twist2& to,
          double seconds, OnSample&& on_sample) {
  const int n = static_cast<int>(std::lround(seconds / robot.info().sample_period_s));
  SensorSample s;
  for (int i = 1; i <= n; ++i) {
    const double a = static_cast<double>(i) / n;
    robot.setWheelSpeeds(wheelsFor(k, Twist2{from.vx_m_s + a * (to.vx_m_s - from.vx_m_s),
                                             from.vy_m_s + a * (to.vy_m_s - from.vy_m_s),
                                             from.wz_rad_s + a * (to.wz_rad_s - from.wz_rad_s)}));
    robot.waitForSample(s, 1.0);
    on_sample(s);
  }
}

inline void ramp(SimRobot& robot, const OmniKinematics<4>& k, const Twist2& from, const Twist2& to,
                 double seconds) {
  ramp(robot, k, from, to, seconds, [](const SensorSample&) {});
}

/// Unwraps a raw counter of `bits` width.
struct Unwrapper {
  explicit Unwrapper(int bits) : modulus(1LL << bits) {}
  long long modulus;
  bool started = false;
  long long last_raw = 0;
  long long value = 0;
  long long update(std::uint32_t raw) {
    const long long r = static_cast<long long>(raw);
    if (!started) {
      started = true;
      value = r >= modulus / 2 ? r - modulus : r;
    } else {
      long long d = (r - last_raw) % modulus;
      if (d >= modulus / 2) d -= modulus;
      if (d < -modulus / 2) d += modulus;
      value += d;
    }
    last_raw = r;
    return value;
  }
};

}  // namespace test
}  // namespace sim
}  // namespace omni
