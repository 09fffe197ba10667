/// @file validation.hpp
/// @brief Construction-time parameter checks that name the parameter, its value
///        and the allowed range in the exception message.
///
/// Every omni_core object validates its parameters once, in its constructor,
/// and throws std::invalid_argument. Update paths never validate again (they
/// only guard against non-finite run-time input).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace omni {

/// Closed or open interval bound used in messages.
enum class Bound { kClosed, kOpen };

/// Tolerance of a unit vector's norm (rolling directions): |norm - 1| <= this.
/// Loose enough for directions written with 7 significant digits (a rotated
/// plant's [-0.0139622, 0.9999025] is 2.4e-8 off), tight enough to catch a
/// vector that is not meant to be a unit one.
inline constexpr double kUnitNormTolerance = 1e-6;

/// `v` with the fewest significant digits (at least 6, the stream default)
/// that read back as the same double, so that a message never shows a value
/// next to a bound it only seems to equal (0.9999996 is not printed "1").
inline std::string formatNumber(double v) {
  char buf[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (!std::isfinite(v) || std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

namespace detail {
inline std::string formatRange(double lo, Bound lo_kind, double hi, Bound hi_kind) {
  std::ostringstream s;
  s << (lo_kind == Bound::kClosed ? '[' : '(');
  if (std::isinf(lo))
    s << "-inf";
  else
    s << formatNumber(lo);
  s << ", ";
  if (std::isinf(hi))
    s << "inf";
  else
    s << formatNumber(hi);
  s << (hi_kind == Bound::kClosed ? ']' : ')');
  return s.str();
}
}  // namespace detail

/// Throws std::invalid_argument unless `value` lies in the given interval.
/// Message: "omni: parameter 'NAME' = VALUE is outside the allowed range RANGE".
inline void requireInRange(const std::string& name, double value, double lo, Bound lo_kind,
                           double hi, Bound hi_kind) {
  const bool lo_ok = lo_kind == Bound::kClosed ? value >= lo : value > lo;
  const bool hi_ok = hi_kind == Bound::kClosed ? value <= hi : value < hi;
  if (std::isnan(value) || !lo_ok || !hi_ok) {
    std::ostringstream s;
    s << "omni: parameter '" << name << "' = " << formatNumber(value)
      << " is outside the allowed range " << detail::formatRange(lo, lo_kind, hi, hi_kind);
    throw std::invalid_argument(s.str());
  }
}

/// value in (0, inf)
inline void requirePositive(const std::string& name, double value) {
  requireInRange(name, value, 0.0, Bound::kOpen, std::numeric_limits<double>::infinity(),
                 Bound::kOpen);
}

/// value in [0, inf)
inline void requireNonNegative(const std::string& name, double value) {
  requireInRange(name, value, 0.0, Bound::kClosed, std::numeric_limits<double>::infinity(),
                 Bound::kOpen);
}

/// value finite
inline void requireFinite(const std::string& name, double value) {
  requireInRange(name, value, -std::numeric_limits<double>::infinity(), Bound::kOpen,
                 std::numeric_limits<double>::infinity(), Bound::kOpen);
}

/// Throws std::invalid_argument with a free-form reason about one parameter.
[[noreturn]] inline void failParameter(const std::string& name, const std::string& reason) {
  throw std::invalid_argument("omni: parameter '" + name + "' " + reason);
}

}  // namespace omni
