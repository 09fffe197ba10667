/// @file range.hpp
/// @brief Allowed intervals of configuration values, with the interval
///        notation of omni_core's validation (validation.hpp), so that a file
///        error and a core error read alike.
#pragma once

#include <limits>
#include <string>

#include "omni_core/validation.hpp"

namespace omni {
namespace config {

/// An interval, each end closed or open; infinite ends allowed. `why`, if
/// given, says why the bounds are where they are; it is part of text(), so
/// every refusal states it.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  Bound lo_kind = Bound::kOpen;
  double hi = std::numeric_limits<double>::infinity();
  Bound hi_kind = Bound::kOpen;
  const char* why = nullptr;

  bool contains(double v) const {
    const bool lo_ok = lo_kind == Bound::kClosed ? v >= lo : v > lo;
    const bool hi_ok = hi_kind == Bound::kClosed ? v <= hi : v < hi;
    return lo_ok && hi_ok;  // false for NaN
  }
  std::string text() const {
    const std::string r = detail::formatRange(lo, lo_kind, hi, hi_kind);
    return why == nullptr ? r : r + " (" + why + ")";
  }
};

/// [lo, hi]
constexpr Range closed(double lo, double hi) { return {lo, Bound::kClosed, hi, Bound::kClosed}; }
/// (lo, hi]
constexpr Range aboveUpTo(double lo, double hi) { return {lo, Bound::kOpen, hi, Bound::kClosed}; }
/// [lo, hi], and why.
constexpr Range closed(double lo, double hi, const char* why) {
  return {lo, Bound::kClosed, hi, Bound::kClosed, why};
}
/// (lo, hi], and why.
constexpr Range aboveUpTo(double lo, double hi, const char* why) {
  return {lo, Bound::kOpen, hi, Bound::kClosed, why};
}
/// any finite number
constexpr Range finite() {
  return {-std::numeric_limits<double>::infinity(), Bound::kOpen,
          std::numeric_limits<double>::infinity(), Bound::kOpen};
}

/// "integers [lo, hi]", the allowed range of an integer key.
inline std::string integersText(long long lo, long long hi) {
  return "integers [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

}  // namespace config
}  // namespace omni
