/// @file nice_ticks.hpp
/// @brief Round axis ticks for the plots of `omni run --out`: steps of
///        1, 2 or 5 x 10^k, so a reader sees 0, 10, 20 and not 25.7.
#pragma once

#include <string>

namespace omni {
namespace cli {

/// Evenly spaced round ticks: first, first + step, ..., first + (count-1) step.
/// The outer ticks enclose the data range, so an axis drawn from first() to
/// last() shows every sample and begins and ends on a labelled value.
struct Ticks {
  double first = 0.0;
  double step = 1.0;
  int count = 2;
  double at(int i) const { return first + step * i; }
  double last() const { return at(count - 1); }
};

/// Whether the outer ticks enclose the range (an axis drawn from tick to
/// tick) or lie inside it (an axis whose limits are fixed otherwise, such as
/// the path panel's, whose scales are equal).
enum class TickFit { kEnclose, kWithin };

/// The finest 1/2/5 x 10^k step whose ticks (enclosing [lo, hi], or inside
/// it) number at most max_ticks (at least 2). An empty or reversed range is
/// widened around lo; non-finite bounds give the ticks of [0, 1].
Ticks niceTicks(double lo, double hi, int max_ticks, TickFit fit = TickFit::kEnclose);

/// Tick `value` printed with as many decimals as `step` needs ("0.1", "20",
/// "0"; never "-0" nor "0.30000000000000004").
std::string tickLabel(double value, double step);

}  // namespace cli
}  // namespace omni
