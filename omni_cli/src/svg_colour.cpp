// Viridis by linear interpolation between nine of its published stops.
#include "svg_colour.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace omni {
namespace cli {

std::string viridis(double f) {
  static const unsigned char kStops[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},
                                             {44, 113, 142}, {33, 144, 141}, {39, 173, 129},
                                             {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
  const double x = std::clamp(std::isfinite(f) ? f : 0.0, 0.0, 1.0) * 8.0;
  const int i = std::min(static_cast<int>(x), 7);
  const double u = x - i;
  char buf[8];
  int c[3];
  for (int k = 0; k < 3; ++k) {
    c[k] = static_cast<int>(std::lround(kStops[i][k] + u * (kStops[i + 1][k] - kStops[i][k])));
  }
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

void drawColourBar(std::string& out, const Box& box, const Axis& axis) {
  const int n = 32;
  for (int i = 0; i < n; ++i) {
    const double h = box.h / n;
    svgRect(out, Box{box.x, box.y + box.h - (i + 1) * h, box.w, h + 0.5},
            "fill=\"" + viridis((i + 0.5) / n) + "\" stroke=\"none\"");
  }
  svgRect(out, box, "fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"");
  for (int i = 0; i < axis.ticks.count; ++i) {
    const double v = axis.ticks.at(i);
    const double y = box.y + box.h - (v - axis.lo) / (axis.hi - axis.lo) * box.h;
    svgLine(out, Px{box.x + box.w, y}, Px{box.x + box.w + 4, y}, "stroke=\"#333333\"");
    svgText(out, Px{box.x + box.w + 7, y + 4}, tickLabel(v, axis.ticks.step), "start", 11);
  }
  const Px at{box.x + box.w + 48, box.y + box.h / 2};
  char rotate[96];
  std::snprintf(rotate, sizeof rotate, "transform=\"rotate(-90 %.1f %.1f)\"", at.x, at.y);
  svgText(out, at, axis.label, "middle", 13, rotate);
}

}  // namespace cli
}  // namespace omni
