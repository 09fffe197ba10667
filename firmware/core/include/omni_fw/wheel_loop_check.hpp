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

inline constexpr int kMaxDegree = 64 + 4;  // speed window + plant, PID, filter

/// Polynomial in z^-1, coefficient i of z^-i.
struct Poly {
  double c[kMaxDegree + 1] = {};
  int degree = 0;
};

inline Poly mul(const Poly& a, const Poly& b) {
  Poly r;
  r.degree = a.degree + b.degree;
  for (int i = 0; i <= a.degree; ++i)
    for (int j = 0; j <= b.degree; ++j) r.c[i + j] += a.c[i] * b.c[j];
  return r;
}
inline Poly add(const Poly& a, const Poly& b) {
  Poly r;
  r.degree = a.degree > b.degree ? a.degree : b.degree;
  for (int i = 0; i <= r.degree; ++i)
    r.c[i] = (i <= a.degree ? a.c[i] : 0.0) + (i <= b.degree ? b.c[i] : 0.0);
  return r;
}
inline Poly scale(Poly a, double k) {
  for (int i = 0; i <= a.degree; ++i) a.c[i] *= k;
  return a;
}
inline Poly poly2(double c0, double c1) {
  Poly p;
  p.degree = 1;
  p.c[0] = c0;
  p.c[1] = c1;
  return p;
}

/// 1 + C(z) S(z) P(z) = 0 as a polynomial in z^-1: P the ZOH motor from
/// volts to the angle increment per tick, S the window average (the
/// position difference over W ticks / (W T), the integrator cancelled), C
/// the firmware's PID (forward-Euler integral, derivative on the measurement
/// through a backward-Euler filter; the loop sees -(whole C) on y).
inline Poly characteristic(double kp, double ti_s, double td_s, const WheelLoopModel& m) {
  const double T = m.tick_s, a = m.damping_per_s, g = m.accel_per_volt_rad_s2;
  // Exact ZOH of dw/dt = -a w + g V (a -> 0: the integrator's limit).
  const double e = std::exp(-a * T);
  const double w_gain = a > 1e-12 ? g / a * (1.0 - e) : g * T;      // w[k+1] = e w + w_gain V
  const double th_w = a > 1e-12 ? (1.0 - e) / a : T;                // angle step from w
  const double th_v = a > 1e-12 ? g / a * (T - th_w) : g * T * T / 2;  // angle step from V
  // angle step / V = z^-1 (th_v + (th_w w_gain - th_v e) z^-1) / (1 - e z^-1)
  Poly num_p;
  num_p.degree = 2;
  num_p.c[1] = th_v;
  num_p.c[2] = th_w * w_gain - th_v * e;
  const Poly den_p = poly2(1.0, -e);
  Poly window;
  window.degree = static_cast<int>(m.speed_window_ticks) - 1;
  for (int i = 0; i <= window.degree; ++i)
    window.c[i] = 1.0 / (static_cast<double>(m.speed_window_ticks) * T);
  const Poly num_y = mul(window, num_p);
  const double alpha = m.derivative_filter_tau_s / (m.derivative_filter_tau_s + T);
  const double ki = std::isfinite(ti_s) ? kp * T / ti_s : 0.0;
  const double kd = kp * td_s * (1.0 - alpha) / T;
  Poly den_c, num_c;
  if (ki == 0.0) {
    den_c = poly2(1.0, -alpha);
    num_c = add(scale(den_c, kp), scale(poly2(1.0, -1.0), kd));
  } else {
    den_c = mul(poly2(1.0, -1.0), poly2(1.0, -alpha));
    Poly integ = mul(poly2(0.0, 1.0), poly2(1.0, -alpha));
    integ.degree = 2;
    num_c = add(add(scale(den_c, kp), scale(integ, ki)),
                scale(mul(poly2(1.0, -1.0), poly2(1.0, -1.0)), kd));
  }
  return add(mul(den_c, den_p), mul(num_c, num_y));
}

/// Every root z of the z^-1 polynomial p has |z| < radius (Schur-Cohn
/// step-down on the coefficients in powers of z, scaled to the radius).
/// NaN or inf anywhere answers false.
inline bool rootsInside(const Poly& p, double radius) {
  int n = p.degree;
  while (n > 0 && p.c[n] == 0.0) --n;  // trailing z^-k: roots at z = 0
  double a[kMaxDegree + 1];
  // a[i]: coefficient of z^i of z^n p(z^-1), evaluated at radius * z.
  double r_pow = 1.0;
  for (int i = 0; i <= n; ++i) {
    a[i] = p.c[n - i] * r_pow;
    r_pow *= radius;
  }
  for (int deg = n; deg >= 1; --deg) {
    if (!std::isfinite(a[deg]) || a[deg] == 0.0) return false;
    const double k = a[0] / a[deg];
    if (!(std::abs(k) < 1.0)) return false;
    double b[kMaxDegree + 1];
    for (int i = 0; i < deg; ++i) b[i] = a[i + 1] - k * a[deg - 1 - i];
    for (int i = 0; i < deg; ++i) a[i] = b[i];
  }
  return true;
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
  if (!d::rootsInside(d::characteristic(kp * margin, ti_s, td_s, m), 1.0) ||
      !d::rootsInside(d::characteristic(kp, ti_s, td_s, m), 1.0)) {
    return WheelGainCheck::kUnstable;
  }
  const double radius = std::exp(-m.tick_s / kWheelLoopMaxTimeConstantS);
  if (!d::rootsInside(d::characteristic(kp, ti_s, td_s, m), radius)) return WheelGainCheck::kSlow;
  return WheelGainCheck::kOk;
}

/// The range of kp the check accepts with this ti_s and td_s, for messages:
/// [lo, hi] by bisection to 0.1 % (lo = 0: every kp down to 0, exclusive);
/// false if no kp in (0, 1e4] passes.
inline bool acceptedKpRange(double ti_s, double td_s, const WheelLoopModel& m, double& lo,
                            double& hi) {
  // Scan for one accepted kp (log grid), then bisect both edges.
  double found = 0.0;
  for (double kp = 1e-3; kp <= kWheelKpCapVPerRadS; kp *= 1.25) {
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
