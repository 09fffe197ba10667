// A plot panel of `omni run --out`: data limits mapped onto a pixel box, the
// frame, the grid, round ticks (nice_ticks.hpp) and the axis labels, each
// naming its quantity and unit ("time [s]").
#pragma once

#include <string>

#include "omni_cli/nice_ticks.hpp"
#include "svg_doc.hpp"

namespace omni {
namespace cli {

/// One axis: its limits, its ticks and its label.
struct Axis {
  double lo = 0.0;
  double hi = 1.0;
  Ticks ticks{};
  std::string label;  ///< quantity [unit]
};

/// An axis from tick to tick around the data [lo, hi] (at most max_ticks).
Axis enclosingAxis(double lo, double hi, int max_ticks, const std::string& label);
/// An axis of fixed limits with round ticks inside them.
Axis fixedAxis(double lo, double hi, int max_ticks, const std::string& label);

/// A panel: a pixel box and its two axes (y up).
struct Panel {
  Box box{};
  Axis x{};
  Axis y{};
  double px(double v) const { return box.x + (v - x.lo) / (x.hi - x.lo) * box.w; }
  double py(double v) const { return box.y + box.h - (v - y.lo) / (y.hi - y.lo) * box.h; }
  Px at(double vx, double vy) const { return Px{px(vx), py(vy)}; }
};

/// The panel's title (left, above its legend rows), grid, frame, ticks and
/// axis labels. Data drawn afterwards lies over the grid.
void drawAxes(std::string& out, const Panel& p, const std::string& title, int legend_rows);

/// Everything drawn between these two stays inside the panel's box.
void beginClip(std::string& out, const Panel& p, const std::string& id);
void endClip(std::string& out);

}  // namespace cli
}  // namespace omni
