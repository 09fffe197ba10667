// Round ticks ("nice numbers"): the finest step of 1, 2 or 5 x 10^k that
// covers the range in few enough ticks.
#include "omni_cli/nice_ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace omni {
namespace cli {

namespace {

/// Ticks of `step` enclosing [lo, hi] or inside it; the tolerance keeps a
/// bound that is already a multiple of the step (0.7 / 0.1 = 6.999...) from
/// adding or losing a tick.
Ticks ticksOf(double lo, double hi, double step, TickFit fit) {
  const double eps = 1e-9;
  const bool enclose = fit == TickFit::kEnclose;
  const double first = enclose ? std::floor(lo / step + eps) : std::ceil(lo / step - eps);
  const double last = enclose ? std::ceil(hi / step - eps) : std::floor(hi / step + eps);
  Ticks t;
  t.first = first * step;
  t.step = step;
  t.count = static_cast<int>(last - first) + 1;
  return t;
}

}  // namespace

Ticks niceTicks(double lo, double hi, int max_ticks, TickFit fit) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return niceTicks(0.0, 1.0, max_ticks, fit);
  max_ticks = std::max(max_ticks, 2);
  if (!(hi > lo)) {
    const double half = lo != 0.0 ? 0.5 * std::abs(lo) : 0.5;
    return niceTicks(lo - half, lo + half, max_ticks, fit);
  }
  // Start one decade below the step that would give max_ticks - 1 intervals
  // and take the first of 1, 2, 5 x 10^k that fits.
  const int first_decade =
      static_cast<int>(std::floor(std::log10((hi - lo) / (max_ticks - 1)))) - 1;
  for (int e = first_decade;; ++e) {
    for (double m : {1.0, 2.0, 5.0}) {
      const Ticks t = ticksOf(lo, hi, m * std::pow(10.0, e), fit);
      if (t.count <= max_ticks) return t;
    }
  }
}

std::string tickLabel(double value, double step) {
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 12);
  if (std::abs(value) < 0.5 * step) value = 0.0;  // no "-0" from first + step * i
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

}  // namespace cli
}  // namespace omni
