// Legend rows above a panel: sample line or marker, then the label.
#include "svg_legend.hpp"

namespace omni {
namespace cli {

namespace {

constexpr double kSampleW = 26.0;  // line sample [px]
constexpr double kCharW = 6.6;     // width of a character at 12 px, about [px]
constexpr double kGap = 18.0;      // between entries [px]
constexpr double kRowH = 18.0;

double entryWidth(const LegendEntry& e) {
  return kSampleW + 6.0 + kCharW * static_cast<double>(e.label.size()) + kGap;
}

/// Where each entry starts (x, row), filling rows left to right.
std::vector<std::pair<double, int>> layout(const Panel& p,
                                           const std::vector<LegendEntry>& entries) {
  std::vector<std::pair<double, int>> at;
  double x = 0.0;
  int row = 0;
  for (const LegendEntry& e : entries) {
    const double w = entryWidth(e);
    if (x > 0.0 && x + w - kGap > p.box.w) {
      x = 0.0;
      ++row;
    }
    at.emplace_back(x, row);
    x += w;
  }
  return at;
}

void drawSample(std::string& out, const LegendEntry& e, Px left) {
  if (e.marker != nullptr) {
    svgMarker(out, Px{left.x + kSampleW / 2, left.y}, e.marker, 4.5, e.style);
  } else {
    svgLine(out, left, Px{left.x + kSampleW, left.y}, e.style);
  }
}

}  // namespace

int legendRows(const Panel& p, const std::vector<LegendEntry>& entries) {
  const auto at = layout(p, entries);
  return at.empty() ? 1 : at.back().second + 1;
}

void drawLegend(std::string& out, const Panel& p, const std::vector<LegendEntry>& entries) {
  const auto at = layout(p, entries);
  const int rows = legendRows(p, entries);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double y = p.box.y - 10 - kRowH * (rows - 1 - at[i].second);
    const Px left{p.box.x + at[i].first, y - 4};
    drawSample(out, entries[i], left);
    svgText(out, Px{left.x + kSampleW + 6, y}, entries[i].label, "start", 12);
  }
}

}  // namespace cli
}  // namespace omni
