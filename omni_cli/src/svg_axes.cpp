// Axes of a plot panel: limits from round ticks, grid, frame, labels.
#include "svg_axes.hpp"

#include <algorithm>
#include <cstdio>

namespace omni {
namespace cli {

namespace {

const char* const kGrid = "stroke=\"#e4e4e4\" stroke-width=\"1\"";
const char* const kTick = "stroke=\"#333333\" stroke-width=\"1\"";

void drawXTicks(std::string& out, const Panel& p) {
  const double bottom = p.box.y + p.box.h;
  for (int i = 0; i < p.x.ticks.count; ++i) {
    const double v = p.x.ticks.at(i);
    const double x = p.px(v);
    svgLine(out, Px{x, p.box.y}, Px{x, bottom}, kGrid);
    svgLine(out, Px{x, bottom}, Px{x, bottom + 5}, kTick);
    svgText(out, Px{x, bottom + 18}, tickLabel(v, p.x.ticks.step), "middle", 11);
  }
  svgText(out, Px{p.box.x + p.box.w / 2, bottom + 38}, p.x.label, "middle", 13);
}

void drawYTicks(std::string& out, const Panel& p) {
  std::size_t widest = 0;
  for (int i = 0; i < p.y.ticks.count; ++i) {
    const double v = p.y.ticks.at(i);
    const double y = p.py(v);
    const std::string label = tickLabel(v, p.y.ticks.step);
    widest = std::max(widest, label.size());
    svgLine(out, Px{p.box.x, y}, Px{p.box.x + p.box.w, y}, kGrid);
    svgLine(out, Px{p.box.x - 5, y}, Px{p.box.x, y}, kTick);
    svgText(out, Px{p.box.x - 8, y + 4}, label, "end", 11);
  }
  // The label clears the widest tick label (about 6.5 px a character at 11 px).
  const Px at{p.box.x - 18 - 6.5 * static_cast<double>(widest), p.box.y + p.box.h / 2};
  char rotate[96];
  std::snprintf(rotate, sizeof rotate, "transform=\"rotate(-90 %.1f %.1f)\"", at.x, at.y);
  svgText(out, at, p.y.label, "middle", 13, rotate);
}

}  // namespace

Axis enclosingAxis(double lo, double hi, int max_ticks, const std::string& label) {
  Axis a;
  a.ticks = niceTicks(lo, hi, max_ticks, TickFit::kEnclose);
  a.lo = a.ticks.first;
  a.hi = a.ticks.last();
  a.label = label;
  return a;
}

Axis fixedAxis(double lo, double hi, int max_ticks, const std::string& label) {
  Axis a;
  a.lo = lo;
  a.hi = hi;
  a.ticks = niceTicks(lo, hi, max_ticks, TickFit::kWithin);
  a.label = label;
  return a;
}

void drawAxes(std::string& out, const Panel& p, const std::string& title, int legend_rows) {
  svgText(out, Px{p.box.x, p.box.y - 12 - 18.0 * legend_rows}, title, "start", 14,
          "font-weight=\"bold\"");
  drawXTicks(out, p);
  drawYTicks(out, p);
  svgRect(out, p.box, "fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"");
}

void beginClip(std::string& out, const Panel& p, const std::string& id) {
  out += "<clipPath id=\"" + id + "\">";
  svgRect(out, p.box, "");
  out += "</clipPath>\n<g clip-path=\"url(#" + id + ")\">\n";
}

void endClip(std::string& out) { out += "</g>\n"; }

}  // namespace cli
}  // namespace omni
