/// @file tuning.cpp
#include "omni_sim/tuning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "omni_config/config_error.hpp"
#include "omni_config/yaml_file.hpp"
#include "omni_core/angles.hpp"
#include "omni_sim/dc_motor.hpp"
#include "omni_sim/sim_robot.hpp"

namespace omni {
namespace sim {

std::vector<double> pOnlyResponse(const SimConfig& config, double kp_v_per_rad_s,
                                  double setpoint_rad_s, double duration_s) {
  SimConfig c = config;
  // P only, past the gain check: the experiment looks for the stability limit.
  c.ultimate_gain_bench_kp_v_per_rad_s = kp_v_per_rad_s;
  SimRobot robot(c, 0);
  const int n = config::toIntChecked("duration_s * physics_rate_hz",
                                     duration_s * c.simulation.physics_rate_hz);
  std::vector<double> trace;
  trace.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    // Every step, as a host refreshes its set points (the firmware's watchdog).
    robot.setWheelSpeeds({setpoint_rad_s, setpoint_rad_s, setpoint_rad_s, setpoint_rad_s});
    robot.stepPhysics();
    trace.push_back(robot.groundTruth().wheel_speed_rad_s[0]);
  }
  return trace;
}

Oscillation analyseOscillation(const std::vector<double>& trace, double dt_s, double t_early_s,
                               double t_mid_s, double t_end_s) {
  Oscillation o;
  const auto index = [&](double t) {
    return std::clamp(static_cast<int>(std::lround(t / dt_s)), 0, static_cast<int>(trace.size()));
  };
  const int i0 = index(t_early_s), i1 = index(t_mid_s), i2 = index(t_end_s);
  const auto p2p = [&](int a, int b, double& mean) {
    if (b <= a) return 0.0;
    double lo = trace[a], hi = trace[a], sum = 0.0;
    for (int i = a; i < b; ++i) {
      lo = std::min(lo, trace[i]);
      hi = std::max(hi, trace[i]);
      sum += trace[i];
    }
    mean = sum / (b - a);
    return hi - lo;
  };
  double mean_early = 0.0, mean_late = 0.0;
  o.p2p_early = p2p(i0, i1, mean_early);
  o.p2p_late = p2p(i1, i2, mean_late);
  // Period from upward crossings of the early-window mean, hysteresis 25 % of the swing.
  const double h = 0.25 * o.p2p_early;
  bool below = false;
  int first = -1, last = -1, crossings = 0;
  for (int i = i0; i < i1; ++i) {
    if (trace[i] < mean_early - h) below = true;
    if (below && trace[i] > mean_early + h) {
      below = false;
      if (first < 0) first = i;
      last = i;
      ++crossings;
    }
  }
  if (crossings >= 3) o.period_s = (last - first) * dt_s / (crossings - 1);
  return o;
}

UltimateGain findUltimateGain(const SimConfig& config, double setpoint_rad_s, double kp_low,
                              double kp_high, int iterations) {
  UltimateGain u;
  const double dt = 1.0 / config.simulation.physics_rate_hz;
  // Windows after the first saturated transient; quantization floor of the
  // true-speed trace is ~0.02 rad/s peak to peak.
  const double t_early = 0.1, t_mid = 0.5, t_end = 1.0;
  const double ratio = 0.9, floor_rad_s = 0.05 * std::abs(setpoint_rad_s);
  double lo = kp_low, hi = kp_high;
  double pu_stable = 0.0;
  for (int it = 0; it < iterations; ++it) {
    const double kp = std::sqrt(lo * hi);
    const Oscillation o = analyseOscillation(pOnlyResponse(config, kp, setpoint_rad_s, t_end), dt,
                                             t_early, t_mid, t_end);
    ++u.runs;
    if (o.sustained(ratio, floor_rad_s)) {
      hi = kp;
    } else {
      lo = kp;
      if (o.period_s > 0.0) pu_stable = o.period_s;
    }
  }
  u.ku_v_per_rad_s = hi;
  u.pu_s = pu_stable;
  if (!(u.pu_s > 0.0))
    throw std::runtime_error("omni_sim: no oscillation period measured below Ku");
  return u;
}

std::string wheelGainRefusal(const SimConfig& config, const PidIdealGains& gains) {
  SimConfig c = config;
  c.wheel_pid.kp_v_per_rad_s = gains.kp;
  c.wheel_pid.ti_s = gains.ti_s;
  c.wheel_pid.td_s = gains.td_s;
  try {
    validateSimConfig(c);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

RelayAutotuneResult relayFeedbackExperiment(const SimConfig& c, double setpoint_rad_s,
                                            double amplitude_v) {
  DcMotor motor(c.motor);
  const double r = c.wheels.radius_m, d = c.wheels.distance_m;
  // The wheel's own inertia, the rotor's through the gearbox, and a quarter of
  // the chassis yaw inertia referred to the rim.
  const double inertia = 0.5 * c.wheels.mass_kg * r * r + motor.reflectedInertia() +
                         c.chassis.inertia_kg_m2[2] * r * r / (4.0 * d * d);
  const double dt = 1.0 / c.simulation.control_rate_hz;
  // speed_window_s * control_rate_hz is a whole number >= 1 (validateSimConfig).
  const int window = std::max(
      1, config::toIntChecked("wheel_pid.speed_window_s", c.wheel_pid.speed_window_s / dt));
  // Bias: the steady voltage for the set point (back-EMF plus friction torque).
  const double motor_speed = c.motor.gear_ratio * setpoint_rad_s;
  const double friction_nm =
      c.motor.coulomb_friction_nm + c.motor.viscous_friction_nm_s_per_rad * motor_speed;
  const double bias_v =
      c.motor.back_emf_v_s_per_rad * motor_speed +
      c.motor.winding_resistance_ohm * friction_nm / c.motor.torque_constant_nm_per_a;
  RelayAutotuneConfig rc;
  rc.relay_amplitude = amplitude_v;
  rc.output_bias = bias_v;
  rc.hysteresis = 0.0;
  rc.cycles_to_average = 6;
  RelayAutotuner relay(rc);
  double w = setpoint_rad_s, angle = 0.0;
  std::vector<double> angle_hist(static_cast<std::size_t>(window) + 1, 0.0);
  const double counts_per_rad = c.motor.encoder_counts_per_wheel_rev / kTwoPi;
  double measured = setpoint_rad_s;
  for (int k = 0; k < 20000 && !relay.done(); ++k) {
    const double u = relay.update(setpoint_rad_s, measured, dt);
    const double torque = motor.step(u, w, dt);
    w += torque / inertia * dt;
    angle += w * dt;
    for (std::size_t i = static_cast<std::size_t>(window); i > 0; --i)
      angle_hist[i] = angle_hist[i - 1];
    angle_hist[0] = std::floor(angle * counts_per_rad) / counts_per_rad;
    if (k >= window)
      measured = (angle_hist[0] - angle_hist[static_cast<std::size_t>(window)]) / (window * dt);
  }
  return relay.result();
}

}  // namespace sim
}  // namespace omni
