// A panel's own legend: rows of entries between its title and its frame, so
// each entry means one thing in one panel.
#pragma once

#include <string>
#include <vector>

#include "svg_axes.hpp"

namespace omni {
namespace cli {

/// One legend entry: a line sample (style, e.g. a dashed stroke) or, with a
/// marker shape ("circle", "diamond", "square"), a marker.
struct LegendEntry {
  std::string label;
  std::string style;
  const char* marker = nullptr;
};

/// The rows the entries need across the panel's width (at least 1).
int legendRows(const Panel& p, const std::vector<LegendEntry>& entries);
/// The entries in rows just above the panel's frame, left to right.
void drawLegend(std::string& out, const Panel& p, const std::vector<LegendEntry>& entries);

}  // namespace cli
}  // namespace omni
