// The colour scale of the error-coloured path: viridis (perceptually even,
// readable in grey and by most colour-blind readers), and its colour bar.
#pragma once

#include <string>

#include "svg_axes.hpp"

namespace omni {
namespace cli {

/// "#rrggbb" of viridis at f in [0, 1] (clamped).
std::string viridis(double f);

/// A vertical colour bar in `box` for the values lo..hi of `axis` (its
/// ticks and label on the right).
void drawColourBar(std::string& out, const Box& box, const Axis& axis);

}  // namespace cli
}  // namespace omni
