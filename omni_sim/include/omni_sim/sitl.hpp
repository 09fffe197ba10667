/// @file sitl.hpp
/// @brief Software in the loop: the Bullet plant with the robot's firmware
///        core (firmware/core) on the simulated board (firmware/sim). One
///        tick = the firmware's control period: the plant runs its physics
///        steps with the H-bridge outputs in force, the board's registers take
///        the new encoder counts and IMU reading, then Firmware::tick() runs
///        and Firmware::sendPending() sends the frames it marked due (as the
///        board's poll() does right after the tick).
///        SimRobot drives the firmware through its command interface, the
///        emulator through its UART: both backends run the same code.
#pragma once

#include <array>
#include <cstdint>

#include "omni_fw/firmware.hpp"
#include "omni_fw_sim/sim_hal.hpp"
#include "omni_sim/plant.hpp"
#include "omni_sim/sim_config.hpp"

namespace omni {
namespace sim {

/// The firmware settings the simulated board boots with (robot.yaml's
/// simulation, motor, wheel_pid and encoder sections). `watchdog_ms` and
/// `boot_id` are the board's. What robot.yaml asks of the firmware is checked
/// by its schema (validateSimConfig: config::ConfigError naming the key);
/// a bad board setting throws std::runtime_error.
omni_fw::Config firmwareConfig(const SimConfig& config, std::uint16_t watchdog_ms,
                               std::uint32_t boot_id);

class Sitl {
 public:
  Sitl(const SimConfig& config, std::uint64_t seed, const omni_fw::Config& firmware_config);

  /// One firmware tick (see the file comment).
  void tick();
  /// One physics step; the firmware ticks after every ticks' worth of steps
  /// (each step when physics_rate_hz == control_rate_hz, the default).
  void stepPhysics();
  /// Firmware ticks per telemetry sample.
  int ticksPerSample() const { return static_cast<int>(fw_.config().telemetry_period_ticks); }
  double tickS() const { return plant_.stepS() * steps_per_tick_; }

  /// Moves the robot (at rest) and stops the firmware's loops.
  void resetPose(const Pose2& world_pose);
  /// An MCU reset: the firmware reboots, the plant goes on.
  void rebootMcu(std::uint32_t boot_id);

  /// Wiring faults of the simulated board, from now on (the injection lives
  /// here, never in the firmware core): wheel i's encoder counts backwards
  /// (its register mirrors the count at the onset), or its motor leads are
  /// swapped (the bridge voltage reaches the motor negated).
  void flipEncoderSign(int wheel);
  void reverseMotor(int wheel);

  omni_fw::Firmware& firmware() { return fw_; }
  const omni_fw::Firmware& firmware() const { return fw_; }
  omni_fw::SimHal& board() { return hal_; }
  Plant& plant() { return plant_; }
  const Plant& plant() const { return plant_; }

 private:
  void latchSensors();

  Plant plant_;
  omni_fw::SimHal hal_;
  int steps_per_tick_ = 1;
  int steps_in_tick_ = 0;  // physics steps done since the last firmware tick
  double supply_v_ = 24.0;
  std::array<bool, kNumWheels> encoder_flipped_{};
  std::array<std::int64_t, kNumWheels> flip_count_{};  // plant count at the flip
  std::array<bool, kNumWheels> motor_reversed_{};
  omni_fw::Firmware fw_;  // last: boots on the board's registers
};

}  // namespace sim
}  // namespace omni
