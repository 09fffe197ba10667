/// @file dc_motor.hpp
/// @brief Brushed DC gear motor with driver limits (PG45 class), referred to
///        the wheel. Pure C++, no Bullet: the simulator applies its torque.
///
///   L di/dt = V - R i - Ke * N * w          (w: wheel speed, N: gear ratio)
///   tau_wheel = N * eta * (Kt i - tau_c * tanh(N w / w_eps) - b N w)
///
/// The current equation is integrated exactly over one step with w held
/// (stable for any L/R vs dt); |V| is clamped to the voltage limit and |i| to
/// the driver current limit. Coulomb friction is smoothed over w_eps =
/// 1 rad/s at the motor shaft to avoid chatter at standstill.
#pragma once

#include <algorithm>
#include <cmath>

#include "omni_sim/sim_config.hpp"

namespace omni {
namespace sim {

class DcMotor {
 public:
  explicit DcMotor(const MotorParams& p) : p_(p) {}

  /// Advances the winding current by dt_s at driver command `voltage_v` with
  /// the wheel turning at `wheel_speed_rad_s`; returns the torque on the
  /// wheel [N m] (the reaction acts on the chassis).
  double step(double voltage_v, double wheel_speed_rad_s, double dt_s) {
    voltage_ = std::clamp(voltage_v, -p_.voltage_limit_v, p_.voltage_limit_v);
    const double motor_speed = p_.gear_ratio * wheel_speed_rad_s;
    const double i_ss =
        (voltage_ - p_.back_emf_v_s_per_rad * motor_speed) / p_.winding_resistance_ohm;
    if (p_.winding_inductance_h > 0.0) {
      const double decay = std::exp(-p_.winding_resistance_ohm * dt_s / p_.winding_inductance_h);
      current_ = i_ss + (current_ - i_ss) * decay;
    } else {
      current_ = i_ss;
    }
    current_ = std::clamp(current_, -p_.current_limit_a, p_.current_limit_a);
    const double friction =
        p_.coulomb_friction_nm * std::tanh(motor_speed / kFrictionSmoothingRadS) +
        p_.viscous_friction_nm_s_per_rad * motor_speed;
    return p_.gear_ratio * p_.gear_efficiency * (p_.torque_constant_nm_per_a * current_ - friction);
  }

  void reset() {
    current_ = 0.0;
    voltage_ = 0.0;
  }
  double current() const { return current_; }  ///< winding current [A]
  double voltage() const { return voltage_; }  ///< applied (clamped) voltage [V]
  /// Rotor inertia seen at the wheel, N^2 J [kg m^2].
  double reflectedInertia() const { return p_.gear_ratio * p_.gear_ratio * p_.rotor_inertia_kg_m2; }

  static constexpr double kFrictionSmoothingRadS = 1.0;

 private:
  MotorParams p_;
  double current_ = 0.0;
  double voltage_ = 0.0;
};

}  // namespace sim
}  // namespace omni
