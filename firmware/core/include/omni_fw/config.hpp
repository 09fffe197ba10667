/// @file config.hpp
/// @brief Build-time facts and boot-time settings of the firmware core,
///        checked without exceptions (validate()).
#pragma once

#include <cstdint>
#include <limits>

#include "omni_fw/wheel_loop_check.hpp"

namespace omni_fw {

/// Scalar of the wheel loops: float on the MCU (the Cortex-M4F's FPU is single
/// precision; double is done in software, ~30x the instructions). A host or
/// target build may define OMNI_FW_DOUBLE to measure the double build; the
/// simulator and the emulator use the default, as the robot does.
#if defined(OMNI_FW_DOUBLE)
using Real = double;
#else
using Real = float;
#endif

inline constexpr std::uint8_t kFirmwareVersionMajor = 1;
inline constexpr std::uint8_t kFirmwareVersionMinor = 0;

/// The ranges validate() enforces, named so that the host's reader of
/// robot.yaml (omni_config's robot schema) refuses what the firmware would.
inline constexpr std::uint32_t kMinTickPeriodUs = 100;
inline constexpr std::uint32_t kMaxTickPeriodUs = 10000;
inline constexpr std::uint32_t kMaxTelemetryPeriodTicks = 1000;
inline constexpr std::uint32_t kMaxStatusPeriodTicks = 60000;
inline constexpr std::uint32_t kMaxSpeedWindowTicks = 64;
inline constexpr Real kMaxWheelSpeedLimitRadS = Real(65.5);  ///< set-point limit, protocol range
inline constexpr std::uint8_t kMinCounterBits = 8;
inline constexpr std::uint8_t kMaxMotorCounterBits = 32;
inline constexpr std::uint8_t kMaxFollowerCounterBits = 16;  ///< the protocol carries 16
/// STATUS period of the simulated board [s] (status_period_ticks = this / tick).
inline constexpr double kStatusPeriodS = 0.5;

/// Everything the core needs to run; the board's main() (or the simulated
/// board) fills it from its build constants or robot.yaml.
struct Config {
  std::uint32_t boot_id = 1;  ///< differs at every boot/reset (board: from a noise source); != 0
  std::uint32_t tick_period_us =
      1000;  ///< period of Firmware::tick() [us]: the wheel loop rate, [100, 10000]
  std::uint32_t telemetry_period_ticks = 10;  ///< TELEMETRY every N ticks, [1, 1000]
  std::uint32_t status_period_ticks = 500;    ///< STATUS every N ticks (0.5 s at 1 kHz), [1, 60000]
  std::uint16_t watchdog_ms =
      500;  ///< stop the motors after this long without SET_SPEEDS, [1, 60000]

  // Wheel speed loops (all four alike), ideal form, output volts.
  Real kp_v_per_rad_s = Real(3);               ///< [V/(rad/s)] finite, > 0
  Real ti_s = Real(0.02);                      ///< integral time [s], (0, inf]
  Real td_s = Real(0.003);                     ///< derivative time [s], [0, inf)
  Real derivative_filter_tau_s = Real(0.002);  ///< D-term measurement filter [s], [0, inf)
  std::uint32_t speed_window_ticks =
      10;                            ///< encoder differencing window of the speed estimate, [1, 64]
  Real supply_voltage_v = Real(24);  ///< H-bridge supply [V]: duty = |u| / supply, > 0
  Real voltage_limit_v = Real(24);   ///< loop output limit [V], (0, supply]
  Real max_wheel_speed_rad_s =
      Real(32.9);  ///< set points beyond +-this are clamped (flag SETPOINT_CLAMPED), (0, 65.5]
  Real at_rest_rad_s =
      Real(0.05);  ///< SET_GAINS accepted only with every |measured speed| <= this, > 0
  // The wheel's linear model the gain check runs on (wheel_loop_check.hpp,
  // docs/firmware.md "Wheel PID gain bounds"); defaults: config/robot.yaml's
  // motor spinning the robot in place.
  Real wheel_accel_per_volt_rad_s2 = Real(44.28);  ///< eta N Kt / (R J) [rad/s^2 per V], > 0
  Real wheel_damping_per_s = Real(32.31);          ///< eta N^2 Kt Ke / (R J) [1/s], >= 0
  /// false only on the simulator's ultimate-gain bench (omni_sim tuning, `omni
  /// tune`), which boots a P loop past its stability limit on purpose to
  /// measure Ku: validate() then skips the margin check of the boot gains.
  /// SET_GAINS checks always; the STM32 board never clears it.
  bool check_boot_gains = true;

  // Encoders.
  std::uint32_t motor_counts_per_rev = 38400;    ///< counts per wheel revolution, > 0
  std::uint32_t follower_counts_per_rev = 2000;  ///< counts per follower revolution, > 0
  std::uint8_t motor_counter_bits = 32;          ///< width of the motor counters, [8, 32]
  std::uint8_t follower_counter_bits =
      16;  ///< width of the follower counters, [8, 16] (protocol limit)
};

/// The setting validate() found out of range (kNone: valid).
enum class ConfigError : std::uint8_t {
  kNone,
  kBootId,
  kTickPeriod,
  kTelemetryPeriod,
  kStatusPeriod,
  kWatchdog,
  kGains,
  kDerivativeFilter,
  kSpeedWindow,
  kSupplyVoltage,
  kVoltageLimit,
  kMaxWheelSpeed,
  kAtRest,
  kMotorCountsPerRev,
  kFollowerCountsPerRev,
  kMotorCounterBits,
  kFollowerCounterBits,
  kWheelModel,
};

/// The gain check's model of one wheel loop with this config's plant, tick,
/// speed window and D filter.
inline WheelLoopModel wheelLoopModel(const Config& c) {
  WheelLoopModel m;
  m.accel_per_volt_rad_s2 = static_cast<double>(c.wheel_accel_per_volt_rad_s2);
  m.damping_per_s = static_cast<double>(c.wheel_damping_per_s);
  m.tick_s = static_cast<double>(c.tick_period_us) * 1e-6;
  m.speed_window_ticks = c.speed_window_ticks;
  m.derivative_filter_tau_s = static_cast<double>(c.derivative_filter_tau_s);
  return m;
}

/// Checks every setting against the range its comment states.
ConfigError validate(const Config& config);
/// The Config field and its allowed range, e.g. "follower_counter_bits in [8, 16]".
const char* describe(ConfigError error);

}  // namespace omni_fw
