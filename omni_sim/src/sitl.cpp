#include "omni_sim/sitl.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace omni {
namespace sim {

namespace {

/// a / b, a whole number by robot.yaml's schema (validateSimConfig).
std::uint32_t ticks(double a, double b) { return static_cast<std::uint32_t>(std::lround(a / b)); }

}  // namespace

omni_fw::Config firmwareConfig(const SimConfig& c, std::uint16_t watchdog_ms,
                               std::uint32_t boot_id) {
  using omni_fw::Real;
  // The schema checks every setting derived below against the firmware's ranges.
  validateSimConfig(c);
  const double tick_s = 1.0 / c.simulation.control_rate_hz;
  omni_fw::Config f;
  f.boot_id = boot_id;
  f.tick_period_us = ticks(1e6, c.simulation.control_rate_hz);
  f.telemetry_period_ticks = ticks(c.simulation.sample_period_s, tick_s);
  f.status_period_ticks = ticks(omni_fw::kStatusPeriodS, tick_s);
  f.watchdog_ms = watchdog_ms;
  f.kp_v_per_rad_s = static_cast<Real>(c.wheel_pid.kp_v_per_rad_s);
  f.ti_s = static_cast<Real>(c.wheel_pid.ti_s);
  f.td_s = static_cast<Real>(c.wheel_pid.td_s);
  if (c.ultimate_gain_bench_kp_v_per_rad_s > 0.0) {
    // Ziegler-Nichols' experiment drives the P loop to sustained oscillation.
    f.kp_v_per_rad_s = static_cast<Real>(c.ultimate_gain_bench_kp_v_per_rad_s);
    f.ti_s = std::numeric_limits<Real>::infinity();
    f.td_s = Real(0);
    f.check_boot_gains = false;
  }
  f.derivative_filter_tau_s = static_cast<Real>(c.wheel_pid.derivative_filter_tau_s);
  f.speed_window_ticks = ticks(c.wheel_pid.speed_window_s, tick_s);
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
  // The wheel model of the gain check (docs/firmware.md, wheel PID gain bounds).
  const config::WheelLoopPlant plant = config::wheelLoopPlant(robotSpecOf(c));
  f.wheel_accel_per_volt_rad_s2 = static_cast<Real>(plant.accel_per_volt_rad_s2);
  f.wheel_damping_per_s = static_cast<Real>(plant.damping_per_s);
  // Only the board's own settings (watchdog_ms, boot_id) can fail here.
  const omni_fw::ConfigError e = omni_fw::validate(f);
  if (e != omni_fw::ConfigError::kNone)
    throw std::runtime_error(std::string("omni_sim: invalid firmware setting: ") +
                             omni_fw::describe(e));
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
  for (int i = 0; i < kNumWheels; ++i) {
    std::int64_t count = plant_.motorCount(i);
    if (encoder_flipped_[i]) count = 2 * flip_count_[i] - count;
    hal_.setMotorCounter(i, static_cast<std::uint32_t>(static_cast<std::uint64_t>(count)));
  }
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
  for (int i = 0; i < kNumWheels; ++i)
    v[i] = motor_reversed_[i] ? -hal_.motorVoltage(i, supply_v_) : hal_.motorVoltage(i, supply_v_);
  plant_.step(v);
  if (++steps_in_tick_ < steps_per_tick_) return;
  steps_in_tick_ = 0;
  latchSensors();
  // The board's main loop sends the tick's frames right after it; so does
  // this board (poll()'s UART reading stays with the caller).
  fw_.tick();
  fw_.sendPending();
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

void Sitl::flipEncoderSign(int wheel) {
  const auto i = static_cast<std::size_t>(wheel);
  flip_count_[i] = plant_.motorCount(wheel);
  encoder_flipped_[i] = true;
}

void Sitl::reverseMotor(int wheel) { motor_reversed_[static_cast<std::size_t>(wheel)] = true; }

void Sitl::rebootMcu(std::uint32_t boot_id) {
  hal_.clearReceive();
  latchSensors();
  fw_.reboot(boot_id);
}

}  // namespace sim
}  // namespace omni
