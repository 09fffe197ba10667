/// @file runaway_detector.hpp
/// @brief The MCU's runaway detector: a wheel whose measured speed stays
///        outside its set-point envelope for more than 50 ms is latched as a
///        runaway (Firmware then cuts all four bridges until reboot). The
///        envelope, per wheel, per tick (docs/firmware.md, "Runaway detector"):
///        - over-speed: |measured| > 1.25 x max_wheel_speed_rad_s (the no-load
///          speed at the voltage limit: no drive reaches it);
///        - wrong way: a non-zero set point and the wheel turning against it
///          by more than the wrong-way speed (10 % of max_wheel_speed_rad_s);
///        - no set point: a zero set point (or a cut bridge) held for 0.2 s
///          (a coast from full speed below the wrong-way speed takes
///          <= 0.13 s) and the wheel still turning faster than the wrong-way
///          speed (the other wheels may be moving the robot);
///        - stopped: the robot told to stop (all four set points zero, or the
///          bridges cut) for 0.5 s (a coast from 1.25 x the set-point limit
///          to at-rest takes <= 0.39 s) and a wheel still faster than
///          at_rest_rad_s.
///        An encoder whose sign flips or a motor wired backwards turns the
///        loop's feedback positive: the wheel runs to its no-load speed
///        against the set point (wrong way) or without one (no set point).
#pragma once

#include <array>
#include <cstdint>

#include "omni_fw/config.hpp"
#include "omni_fw/hal.hpp"

namespace omni_fw {

class RunawayDetector {
 public:
  static constexpr std::uint32_t kPersistMs = 50;   ///< out of envelope this long latches
  static constexpr std::uint32_t kIdleGraceMs = 200;  ///< zero set point before "no set point"
  static constexpr std::uint32_t kStopGraceMs = 500;  ///< robot stopped before "stopped"
  static constexpr Real kOverSpeedFactor = Real(1.25);
  static constexpr Real kWrongWayFraction = Real(0.1);

  /// Thresholds from the firmware's config (max_wheel_speed_rad_s, tick).
  void configure(const Config& config);
  /// Clears the latch and the timers (boot, reboot).
  void reset();
  /// One tick for wheel i: its set point in force and its measured speed
  /// [rad/s]; `stop` true while the robot is told to stop (all four set
  /// points zero, or the bridges cut). Returns the latched wheel mask (bit i:
  /// wheel i).
  std::uint8_t update(int wheel, Real setpoint_rad_s, Real measured_rad_s, bool stop);
  std::uint8_t latched() const { return latched_; }
  Real wrongWayRadS() const { return wrong_way_rad_s_; }

 private:
  Real over_speed_rad_s_ = Real(41.1);
  Real wrong_way_rad_s_ = Real(3.29);
  Real at_rest_rad_s_ = Real(0.05);
  std::uint32_t persist_ticks_ = kPersistMs;
  std::uint32_t idle_grace_ticks_ = kIdleGraceMs;
  std::uint32_t stop_grace_ticks_ = kStopGraceMs;
  std::array<std::uint32_t, kNumMotors> out_ticks_{};   // consecutive ticks out of envelope
  std::array<std::uint32_t, kNumMotors> idle_ticks_{};  // consecutive ticks without a set point
  std::array<std::uint32_t, kNumMotors> stop_ticks_{};  // consecutive ticks told to stop
  std::uint8_t latched_ = 0;
};

}  // namespace omni_fw
