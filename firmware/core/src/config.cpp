#include "omni_fw/config.hpp"

#include <cmath>

#include "omni_core/basic_pid.hpp"

namespace omni_fw {

ConfigError validate(const Config& c) {
  const auto positive = [](Real v) { return v > Real(0) && std::isfinite(v); };
  if (c.boot_id == 0) return ConfigError::kBootId;
  if (c.tick_period_us < kMinTickPeriodUs || c.tick_period_us > kMaxTickPeriodUs)
    return ConfigError::kTickPeriod;
  if (c.telemetry_period_ticks < 1 || c.telemetry_period_ticks > kMaxTelemetryPeriodTicks)
    return ConfigError::kTelemetryPeriod;
  if (c.status_period_ticks < 1 || c.status_period_ticks > kMaxStatusPeriodTicks)
    return ConfigError::kStatusPeriod;
  if (c.watchdog_ms < 1 || c.watchdog_ms > 60000) return ConfigError::kWatchdog;
  const omni::BasicPidIdealGains<Real> gains{c.kp_v_per_rad_s, c.ti_s, c.td_s};
  if (omni::checkPidGains(gains) != omni::PidParam::kNone || !(c.kp_v_per_rad_s > Real(0)))
    return ConfigError::kGains;
  if (!(c.derivative_filter_tau_s >= Real(0)) || !std::isfinite(c.derivative_filter_tau_s))
    return ConfigError::kDerivativeFilter;
  if (c.speed_window_ticks < 1 || c.speed_window_ticks > kMaxSpeedWindowTicks)
    return ConfigError::kSpeedWindow;
  if (!positive(c.wheel_accel_per_volt_rad_s2) || !(c.wheel_damping_per_s >= Real(0)) ||
      !std::isfinite(c.wheel_damping_per_s))
    return ConfigError::kWheelModel;
  // The boot gains pass the check SET_GAINS applies (wheel_loop_check.hpp).
  if (c.check_boot_gains &&
      checkWheelGains(static_cast<double>(c.kp_v_per_rad_s), static_cast<double>(c.ti_s),
                      static_cast<double>(c.td_s), wheelLoopModel(c)) != WheelGainCheck::kOk)
    return ConfigError::kGains;
  if (!positive(c.supply_voltage_v)) return ConfigError::kSupplyVoltage;
  if (!positive(c.voltage_limit_v) || c.voltage_limit_v > c.supply_voltage_v)
    return ConfigError::kVoltageLimit;
  if (!positive(c.max_wheel_speed_rad_s) || c.max_wheel_speed_rad_s > kMaxWheelSpeedLimitRadS)
    return ConfigError::kMaxWheelSpeed;
  if (!positive(c.at_rest_rad_s)) return ConfigError::kAtRest;
  if (c.motor_counts_per_rev == 0) return ConfigError::kMotorCountsPerRev;
  if (c.follower_counts_per_rev == 0) return ConfigError::kFollowerCountsPerRev;
  if (c.motor_counter_bits < kMinCounterBits || c.motor_counter_bits > kMaxMotorCounterBits)
    return ConfigError::kMotorCounterBits;
  if (c.follower_counter_bits < kMinCounterBits ||
      c.follower_counter_bits > kMaxFollowerCounterBits)
    return ConfigError::kFollowerCounterBits;
  return ConfigError::kNone;
}

const char* describe(ConfigError e) {
  switch (e) {
    case ConfigError::kNone:
      return "valid";
    case ConfigError::kBootId:
      return "boot_id must not be 0";
    case ConfigError::kTickPeriod:
      return "tick_period_us in [100, 10000]";
    case ConfigError::kTelemetryPeriod:
      return "telemetry_period_ticks in [1, 1000]";
    case ConfigError::kStatusPeriod:
      return "status_period_ticks in [1, 60000]";
    case ConfigError::kWatchdog:
      return "watchdog_ms in [1, 60000]";
    case ConfigError::kGains:
      return "kp_v_per_rad_s, ti_s, td_s: a wheel loop stable with margin "
             "(omni_fw/wheel_loop_check.hpp; docs/firmware.md, wheel PID gain bounds)";
    case ConfigError::kDerivativeFilter:
      return "derivative_filter_tau_s in [0, inf)";
    case ConfigError::kSpeedWindow:
      return "speed_window_ticks in [1, 64]";
    case ConfigError::kSupplyVoltage:
      return "supply_voltage_v in (0, inf)";
    case ConfigError::kVoltageLimit:
      return "voltage_limit_v in (0, supply_voltage_v]";
    case ConfigError::kMaxWheelSpeed:
      return "max_wheel_speed_rad_s in (0, 65.5]";
    case ConfigError::kAtRest:
      return "at_rest_rad_s in (0, inf)";
    case ConfigError::kMotorCountsPerRev:
      return "motor_counts_per_rev > 0";
    case ConfigError::kFollowerCountsPerRev:
      return "follower_counts_per_rev > 0";
    case ConfigError::kMotorCounterBits:
      return "motor_counter_bits in [8, 32]";
    case ConfigError::kFollowerCounterBits:
      return "follower_counter_bits in [8, 16] (the protocol carries 16)";
    case ConfigError::kWheelModel:
      return "wheel_accel_per_volt_rad_s2 in (0, inf), wheel_damping_per_s in [0, inf)";
  }
  return "unknown";
}

}  // namespace omni_fw
