/// @file wheel_loop_check.hpp
/// @brief The one check of wheel PID gains, for the MCU and the host alike:
///        a gain set is accepted only if the linear model of one wheel speed
///        loop -- the motor referred to the wheel, held over each 1 kHz tick
///        (ZOH), the encoder speed window, and the firmware's discrete PID --
///        is stable with margin: with its whole controller scaled by the
///        gain margin kWheelLoopGainMargin it still is, and at the nominal
///        gains every closed-loop pole lies inside the radius of a decay
///        time constant kWheelLoopMaxTimeConstantS. Derivation, numbers and
///        the margin: docs/firmware.md, "Wheel PID gain bounds".
///
/// Header-only and freestanding (<cmath>, <cstdint>; no heap, no
/// exceptions), so that the firmware core (SET_GAINS, its boot config),
/// robot.yaml's schema (omni_config), SerialRobot (omni_serial) and `omni
/// tune` use the very same function without linking the core. It computes in
/// double: on the MCU it runs only in poll() (SET_GAINS) and at boot, never
/// in the 1 kHz tick.
#pragma once

#include <cmath>
#include <cstdint>

namespace omni_fw {

/// Linear model of one wheel speed loop: dw/dt = -damping * w + accel * V,
/// w the wheel speed [rad/s], V the bridge voltage [V] (docs/firmware.md).
struct WheelLoopModel {
  /// eta N Kt / (R J): wheel acceleration per bridge volt [rad/s^2 per V].
  double accel_per_volt_rad_s2 = 44.28;
  /// eta N^2 Kt Ke / (R J): back-EMF braking rate [1/s], >= 0.
  double damping_per_s = 32.31;
  double tick_s = 0.001;                  ///< loop period [s]
  std::uint32_t speed_window_ticks = 10;  ///< encoder differencing window [ticks], [1, 64]
  double derivative_filter_tau_s = 0.001;  ///< the PID's D-term measurement filter [s]
};

/// The margins (docs/firmware.md, "Wheel PID gain bounds").
inline constexpr double kWheelLoopGainMargin = 1.8;  ///< controller x 1.8 still stable
inline constexpr double kWheelLoopMaxTimeConstantS = 0.1;  ///< slowest closed-loop mode [s]
/// Outside these the loop is refused before any model is built: the float
/// range the wire carries and the schema's unit-slip caps.
inline constexpr double kWheelKpCapVPerRadS = 1e4;
inline constexpr double kWheelTdCapS = 10.0;

/// Result of checkWheelGains (kOk: accepted).
enum class WheelGainCheck : std::uint8_t {
  kOk,
  kForm,      ///< not kp in (0, 1e4], ti in (0, inf], td in [0, 10] or a bad model
  kUnstable,  ///< the loop model is unstable, or stable without the margin
  kSlow,      ///< stable, but a closed-loop mode decays slower than 0.1 s
};

namespace wheel_loop_detail {

inline constexpr int kMaxDegree = 64 + 3;  // speed window + plant, PID, filter

/// Polynomial in z^-1, coefficient i of z^-i. The MCU runs this on its 4 KiB
/// stack: at most three of these (1.6 KiB) are alive at once.
struct Poly {
  double c[kMaxDegree + 1];
  int degree;
};

/// 1 + C(z) S(z) P(z) = 0 as a polynomial in z^-1: P the ZOH motor from
/// volts to the angle increment per tick, S the window average (the
/// position difference over W ticks / (W T), the integrator cancelled), C
/// the firmware's PID (forward-Euler integral, derivative on the measurement
/// through a backward-Euler filter; the loop sees -(whole C) on y):
///   den_C (1 - e z^-1) + num_C num_P (sum_{j<W} z^-j) / (W T) = 0.
inline void characteristic(double kp, double ti_s, double td_s, const WheelLoopModel& m,
                           Poly& out) {
  const double T = m.tick_s, a = m.damping_per_s, g = m.accel_per_volt_rad_s2;
  // Exact ZOH of dw/dt = -a w + g V (a -> 0: the integrator's limit).
  const double e = std::exp(-a * T);
  const double w_gain = a > 1e-12 ? g / a * (1.0 - e) : g * T;         // w[k+1] = e w + w_gain V
  const double th_w = a > 1e-12 ? (1.0 - e) / a : T;                   // angle step from w
  const double th_v = a > 1e-12 ? g / a * (T - th_w) : g * T * T / 2;  // angle step from V
  // angle step / V = (th_v z^-1 + (th_w w_gain - th_v e) z^-2) / (1 - e z^-1)
  const double num_p[3] = {0.0, th_v, th_w * w_gain - th_v * e};
  const double alpha = m.derivative_filter_tau_s / (m.derivative_filter_tau_s + T);
  const double ki = std::isfinite(ti_s) ? kp * T / ti_s : 0.0;
  const double kd = kp * td_s * (1.0 - alpha) / T;
  // PID = num_c / den_c, degree <= 2.
  double den_c[3] = {1.0, -alpha, 0.0};
  double num_c[3] = {kp + kd, -kp * alpha - kd, 0.0};
  if (ki != 0.0) {  // times (1 - z^-1), plus ki z^-1 (1 - alpha z^-1)
    den_c[0] = 1.0;
    den_c[1] = -1.0 - alpha;
    den_c[2] = alpha;
    num_c[0] = kp + kd;
    num_c[1] = -kp * (1.0 + alpha) + ki - 2.0 * kd;
    num_c[2] = kp * alpha - ki * alpha + kd;
  }
  // q = num_c num_p (degree <= 4), r = den_c (1 - e z^-1) (degree <= 3).
  double q[5] = {}, r[4] = {};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) q[i + j] += num_c[i] * num_p[j];
    r[i] += den_c[i];
    r[i + 1] -= e * den_c[i];
  }
  const int w = static_cast<int>(m.speed_window_ticks);
  const double w0 = 1.0 / (static_cast<double>(w) * T);
  out.degree = w + 3;
  for (int i = 0; i <= out.degree; ++i) {
    double sum = 0.0;  // (q * window)[i]
    for (int j = 0; j < 5; ++j)
      if (i - j >= 0 && i - j < w) sum += q[j];
    out.c[i] = w0 * sum + (i < 4 ? r[i] : 0.0);
  }
}

/// Every root z of the z^-1 polynomial p has |z| < radius (Schur-Cohn
/// step-down on the coefficients in powers of z, scaled to the radius).
/// NaN or inf anywhere answers false.
inline bool rootsInside(const Poly& p, double radius) {
  int n = p.degree;
  while (n > 0 && p.c[n] == 0.0) --n;  // trailing z^-k: roots at z = 0
  Poly a, b;
  // a.c[i]: coefficient of z^i of z^n p(z^-1), evaluated at radius * z.
  double r_pow = 1.0;
  for (int i = 0; i <= n; ++i) {
    a.c[i] = p.c[n - i] * r_pow;
    r_pow *= radius;
  }
  for (int deg = n; deg >= 1; --deg) {
    if (!std::isfinite(a.c[deg]) || a.c[deg] == 0.0) return false;
    const double k = a.c[0] / a.c[deg];
    if (!(std::abs(k) < 1.0)) return false;
    for (int i = 0; i < deg; ++i) b.c[i] = a.c[i + 1] - k * a.c[deg - 1 - i];
    for (int i = 0; i < deg; ++i) a.c[i] = b.c[i];
  }
  return true;
}

/// The characteristic polynomial of these gains has every root inside radius.
inline bool loopRootsInside(double kp, double ti_s, double td_s, const WheelLoopModel& m,
                            double radius) {
  Poly p;
  characteristic(kp, ti_s, td_s, m, p);
  return rootsInside(p, radius);
}

inline bool modelValid(const WheelLoopModel& m) {
  return m.accel_per_volt_rad_s2 > 0.0 && std::isfinite(m.accel_per_volt_rad_s2) &&
         m.damping_per_s >= 0.0 && std::isfinite(m.damping_per_s) && m.tick_s > 0.0 &&
         std::isfinite(m.tick_s) && m.speed_window_ticks >= 1 && m.speed_window_ticks <= 64 &&
         m.derivative_filter_tau_s >= 0.0 && std::isfinite(m.derivative_filter_tau_s);
}

}  // namespace wheel_loop_detail

/// The check (see the file comment). ti_s = +inf disables the I term.
inline WheelGainCheck checkWheelGains(double kp, double ti_s, double td_s,
                                      const WheelLoopModel& m) {
  namespace d = wheel_loop_detail;
  if (!(kp > 0.0 && kp <= kWheelKpCapVPerRadS) || !(ti_s > 0.0) || !(td_s >= 0.0) ||
      !(td_s <= kWheelTdCapS) || !d::modelValid(m)) {
    return WheelGainCheck::kForm;
  }
  const double margin = kWheelLoopGainMargin;
  // The loop scaled by the margin (kp scales the whole ideal-form PID), and
  // the nominal loop: if both are stable, so is every loop gain between for
  // this plant (its root locus crosses the unit circle once; the property
  // test in test/firmware checks gains inside the bound on the SITL plant).
  if (!d::loopRootsInside(kp * margin, ti_s, td_s, m, 1.0) ||
      !d::loopRootsInside(kp, ti_s, td_s, m, 1.0)) {
    return WheelGainCheck::kUnstable;
  }
  const double radius = std::exp(-m.tick_s / kWheelLoopMaxTimeConstantS);
  if (!d::loopRootsInside(kp, ti_s, td_s, m, radius)) return WheelGainCheck::kSlow;
  return WheelGainCheck::kOk;
}

/// The range of kp the check accepts with this ti_s and td_s, for messages:
/// [lo, hi] by bisection to 0.1 % (lo = 0: every kp down to 0, exclusive);
/// false if no kp in (0, 1e4] passes.
inline bool acceptedKpRange(double ti_s, double td_s, const WheelLoopModel& m, double& lo,
                            double& hi) {
  // Scan for one accepted kp (log grid), then bisect both edges.
  double found = 0.0;
  for (int i = 0; i <= 72; ++i) {  // kp = 1e-3 x 1.25^i: 1e-3 .. 1e4
    const double kp = 1e-3 * std::pow(1.25, i);
    if (checkWheelGains(kp, ti_s, td_s, m) == WheelGainCheck::kOk) {
      found = kp;
      break;
    }
  }
  if (found == 0.0) return false;
  const auto edge = [&](double in, double out) {
    for (int i = 0; i < 60 && std::abs(out - in) > 1e-3 * in; ++i) {
      const double mid = 0.5 * (in + out);
      (checkWheelGains(mid, ti_s, td_s, m) == WheelGainCheck::kOk ? in : out) = mid;
    }
    return in;
  };
  lo = found <= 1e-3 ? 0.0 : edge(found, found / 1.25);
  double out_hi = found;
  while (out_hi <= kWheelKpCapVPerRadS &&
         checkWheelGains(out_hi, ti_s, td_s, m) == WheelGainCheck::kOk)
    out_hi *= 1.25;
  hi = edge(found, out_hi);
  return true;
}

}  // namespace omni_fw
