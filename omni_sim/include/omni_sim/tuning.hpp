/// @file tuning.hpp
/// @brief Ziegler-Nichols ultimate-gain (closed-loop) tuning of the wheel
///        speed loops, run on the simulated robot itself.
///
/// Procedure (the paper's "Ziegler-Nichols 2", Sec. IV.A): with the integral
/// and derivative terms off, raise the proportional gain until the wheel
/// speed oscillates with constant amplitude: that gain is Ku and the
/// oscillation period Pu. Here the robot stands on the floor and spins in
/// place (all four set points equal, 100 rpm as in the paper), so every
/// wheel carries its share of the chassis inertia. The step from rest
/// saturates the driver, so the loop is started with a large swing: above Ku
/// it keeps oscillating (a limit cycle bounded by the voltage and friction
/// limits), below Ku the swing decays to the encoder-quantization floor.
/// Ku is found by bisection on that criterion; Pu is the oscillation period
/// of the largest stable gain, where the swing is still linear.
#pragma once

#include <string>
#include <vector>

#include "omni_core/pid.hpp"
#include "omni_core/relay_autotune.hpp"
#include "omni_core/ziegler_nichols.hpp"
#include "omni_sim/sim_config.hpp"

namespace omni {
namespace sim {

/// Wheel-1 speed (true, rad/s) at every physics step of a P-only run from
/// rest with all four set points = setpoint_rad_s (spin in place).
std::vector<double> pOnlyResponse(const SimConfig& config, double kp_v_per_rad_s,
                                  double setpoint_rad_s, double duration_s);

/// Oscillation of a trace: peak-to-peak amplitude in an early and a late
/// window, and the period (mean spacing of upward crossings of the window
/// mean, with hysteresis) in the early window.
struct Oscillation {
  double p2p_early = 0.0;  ///< peak-to-peak in [t_early, t_mid) [trace units]
  double p2p_late = 0.0;   ///< peak-to-peak in [t_mid, t_end) [trace units]
  double period_s = 0.0;   ///< 0 if fewer than two full periods were seen
  /// Sustained: the late swing is at least `ratio` of the early one and
  /// larger than `noise_floor`.
  bool sustained(double ratio, double noise_floor) const {
    return p2p_late > noise_floor && p2p_late >= ratio * p2p_early;
  }
};
Oscillation analyseOscillation(const std::vector<double>& trace, double dt_s, double t_early_s,
                               double t_mid_s, double t_end_s);

struct UltimateGain {
  double ku_v_per_rad_s = 0.0;  ///< ultimate proportional gain [V/(rad/s)]
  double pu_s = 0.0;            ///< ultimate period [s]
  int runs = 0;                 ///< simulations performed
};

/// Bisection for the gain at which the oscillation neither grows nor decays.
UltimateGain findUltimateGain(const SimConfig& config, double setpoint_rad_s, double kp_low,
                              double kp_high, int iterations);

/// Classic ZN PID rules (ideal form, omni_core ziegler_nichols.hpp):
/// Kp = 0.6 Ku, Ti = Pu / 2, Td = Pu / 8.
inline PidIdealGains zieglerNicholsPid(const UltimateGain& u) {
  return zieglerNichols(ZieglerNicholsRule::kClassicPid, u.ku_v_per_rad_s, u.pu_s);
}

/// Relay feedback (Astrom-Hagglund) on one motor of the model, outside
/// Bullet: DcMotor driving the inertia one wheel sees when the robot spins in
/// place, measured as the wheel loops measure it (encoder counts differenced
/// over wheel_pid.speed_window_s). Ends after 20000 control steps at most.
/// Whether the firmware would accept `gains` on this robot: robot.yaml's
/// schema with them in wheel_pid (the one gain check, omni_fw/
/// wheel_loop_check.hpp). Empty if accepted, else the refusal naming the
/// allowed kp range.
std::string wheelGainRefusal(const SimConfig& config, const PidIdealGains& gains);

RelayAutotuneResult relayFeedbackExperiment(const SimConfig& config, double setpoint_rad_s,
                                            double amplitude_v);

}  // namespace sim
}  // namespace omni
