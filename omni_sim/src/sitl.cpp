#include "omni_sim/sitl.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace omni {
namespace sim {

namespace {

std::string where(const SimConfig& c) {
  return c.robot_file.empty() ? std::string() : " (file " + c.robot_file + ")";
}

std::uint32_t wholeRatio(const SimConfig& c, const char* key, double a, double b, std::uint32_t lo,
                         std::uint32_t hi) {
  const double r = a / b;
  const long n = std::lround(r);
  if (std::abs(r - static_cast<double>(n)) > 1e-9 * std::max(1.0, r) || n < static_cast<long>(lo) ||
      n > static_cast<long>(hi)) {
    throw std::runtime_error(
        "omni_sim: config key '" + std::string(key) + "' = " + std::to_string(a) +
        " must be a whole number of firmware ticks (" + std::to_string(b) + " s) in [" +
        std::to_string(lo) + ", " + std::to_string(hi) + "]" + where(c));
  }
  return static_cast<std::uint32_t>(n);
}

}  // namespace

omni_fw::Config firmwareConfig(const SimConfig& c, std::uint16_t watchdog_ms,
                               std::uint32_t boot_id) {
  using omni_fw::Real;
  validateSimConfig(c);
  const double tick_s = 1.0 / c.simulation.control_rate_hz;
  omni_fw::Config f;
  f.boot_id = boot_id;
  f.tick_period_us = static_cast<std::uint32_t>(std::lround(tick_s * 1e6));
  if (std::abs(f.tick_period_us * 1e-6 - tick_s) > 1e-12 || f.tick_period_us < 100 ||
      f.tick_period_us > 10000)
    throw std::runtime_error(
        "omni_sim: config key 'simulation.control_rate_hz' = " +
        std::to_string(c.simulation.control_rate_hz) +
        ": the firmware tick must be a whole number of microseconds in [100, 10000]" + where(c));
  f.telemetry_period_ticks =
      wholeRatio(c, "simulation.sample_period_s", c.simulation.sample_period_s, tick_s, 1, 1000);
  f.status_period_ticks =
      wholeRatio(c, "simulation.control_rate_hz (STATUS every 0.5 s)", 0.5, tick_s, 1, 60000);
  f.watchdog_ms = watchdog_ms;
  f.kp_v_per_rad_s = static_cast<Real>(c.wheel_pid.kp_v_per_rad_s);
  f.ti_s = static_cast<Real>(c.wheel_pid.ti_s);
  f.td_s = static_cast<Real>(c.wheel_pid.td_s);
  f.derivative_filter_tau_s = static_cast<Real>(c.wheel_pid.derivative_filter_tau_s);
  f.speed_window_ticks =
      wholeRatio(c, "wheel_pid.speed_window_s", c.wheel_pid.speed_window_s, tick_s, 1, 64);
  f.supply_voltage_v = static_cast<Real>(c.motor.supply_voltage_v);
  f.voltage_limit_v = static_cast<Real>(c.motor.voltage_limit_v);
  // The set-point limit: the motors' no-load wheel speed at the voltage limit.
  f.max_wheel_speed_rad_s = static_cast<Real>(c.motor.voltage_limit_v /
                                              (c.motor.back_emf_v_s_per_rad * c.motor.gear_ratio));
  f.motor_counts_per_rev =
      static_cast<std::uint32_t>(std::lround(c.motor.encoder_counts_per_wheel_rev));
  f.follower_counts_per_rev =
      static_cast<std::uint32_t>(std::lround(c.followers.followers[0].counts_per_rev));
  f.motor_counter_bits = static_cast<std::uint8_t>(c.motor.counter_bits);
  f.follower_counter_bits = static_cast<std::uint8_t>(c.followers.counter_bits);
  if (c.followers.counter_bits > 16)
    throw std::runtime_error(
        "omni_sim: config key 'followers.counter_bits' = " +
        std::to_string(c.followers.counter_bits) +
        ": the microcontroller's protocol carries follower counters of at most 16 bits" + where(c));
  const omni_fw::ConfigError e = omni_fw::validate(f);
  if (e != omni_fw::ConfigError::kNone)
    throw std::runtime_error(
        std::string("omni_sim: robot.yaml gives the firmware an invalid setting: ") +
        omni_fw::describe(e) + where(c));
  return f;
}

Sitl::Sitl(const SimConfig& config, std::uint64_t seed, const omni_fw::Config& firmware_config)
    : plant_(config, seed),
      steps_per_tick_(static_cast<int>(
          std::lround(config.simulation.physics_rate_hz / config.simulation.control_rate_hz))),
      supply_v_(config.motor.supply_voltage_v),
      // The board's registers hold the plant's state before the firmware
      // boots on them (it takes its counter bases at boot).
      fw_((latchSensors(), hal_), firmware_config) {
  if (fw_.configError() != omni_fw::ConfigError::kNone)
    throw std::runtime_error(std::string("omni_sim: invalid firmware setting: ") +
                             omni_fw::describe(fw_.configError()));
}

void Sitl::latchSensors() {
  for (int i = 0; i < kNumWheels; ++i)
    hal_.setMotorCounter(
        i, static_cast<std::uint32_t>(static_cast<std::uint64_t>(plant_.motorCount(i))));
  for (int k = 0; k < kNumFollowers; ++k)
    hal_.setFollowerCounter(
        k, static_cast<std::uint32_t>(static_cast<std::uint64_t>(plant_.followerCount(k))));
  ImuReading r;
  if (plant_.takeImu(r)) hal_.setImuSample(omni_fw::imuToRegisters(r));
  hal_.setMicroseconds(static_cast<std::uint32_t>(
      std::llround(static_cast<double>(plant_.steps()) * plant_.stepS() * 1e6)));
}

void Sitl::stepPhysics() {
  std::array<double, kNumWheels> v{};
  for (int i = 0; i < kNumWheels; ++i) v[i] = hal_.motorVoltage(i, supply_v_);
  plant_.step(v);
  if (++steps_in_tick_ < steps_per_tick_) return;
  steps_in_tick_ = 0;
  latchSensors();
  fw_.tick();
}

void Sitl::tick() {
  do {
    stepPhysics();
  } while (steps_in_tick_ != 0);
}

void Sitl::resetPose(const Pose2& world_pose) {
  plant_.resetPose(world_pose);
  latchSensors();
  fw_.stopAndResetLoops();
}

void Sitl::rebootMcu(std::uint32_t boot_id) {
  hal_.clearReceive();
  latchSensors();
  fw_.reboot(boot_id);
}

}  // namespace sim
}  // namespace omni
