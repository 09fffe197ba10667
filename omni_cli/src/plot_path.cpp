// The path panel: limits with equal scales, the route, the magnified and
// coloured deviation (or the bare estimate without ground truth), markers.
#include "plot_path.hpp"

#include <algorithm>
#include <cmath>

#include "svg_colour.hpp"
#include "svg_legend.hpp"

namespace omni {
namespace cli {

namespace {

const char* const kRouteStyle = "stroke=\"#222222\" stroke-width=\"1.5\" stroke-dasharray=\"7 4\"";
const char* const kEstimateStyle = "stroke=\"#1f77b4\" stroke-width=\"2\"";
const char* const kStartStyle = "fill=\"white\" stroke=\"#222222\" stroke-width=\"1.5\"";
const char* const kWaypointStyle = "fill=\"#222222\" stroke=\"none\"";
constexpr int kColourBins = 24;

/// The points drawn: the ground truth with its offset from the route
/// magnified by k, or the estimate where there is no ground truth [m].
std::vector<Pose2> drawnPath(const std::vector<RunRow>& rows, const PlotData& d, bool has_truth,
                             double k) {
  std::vector<Pose2> p;
  p.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Pose2& q = has_truth ? rows[i].truth : rows[i].estimate;
    const double gx = has_truth ? (k - 1.0) * d.offset[i].ex_m : 0.0;
    const double gy = has_truth ? (k - 1.0) * d.offset[i].ey_m : 0.0;
    p.push_back(Pose2{q.x_m + gx, q.y_m + gy, q.yaw_rad});
  }
  return p;
}

/// Equal metres per pixel on both axes around everything drawn, 6 % margin.
Panel pathPanel(const Box& box, const std::vector<Pose2>& route, const std::vector<Pose2>& path) {
  double x0 = route.front().x_m, x1 = x0, y0 = route.front().y_m, y1 = y0;
  for (const std::vector<Pose2>* v : {&route, &path}) {
    for (const Pose2& q : *v) {
      x0 = std::min(x0, q.x_m);
      x1 = std::max(x1, q.x_m);
      y0 = std::min(y0, q.y_m);
      y1 = std::max(y1, q.y_m);
    }
  }
  const double span = std::max({x1 - x0, (y1 - y0) * box.w / box.h, 0.1}) * 1.12;
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1), half_h = 0.5 * span * box.h / box.w;
  Panel p;
  p.box = box;
  p.x = fixedAxis(cx - span / 2, cx + span / 2, 8, "x [m]");
  p.y = fixedAxis(cy - half_h, cy + half_h, 8, "y [m]");
  return p;
}

/// The deviation as runs of one colour bin each (one polyline per run).
void drawColouredPath(std::string& out, const Panel& p, const std::vector<Pose2>& path,
                      const PlotData& d, const Axis& colour) {
  const std::size_t step = path.size() / 3000 + 1;
  std::vector<Px> run;
  int bin = -1;
  for (std::size_t i = 0; i < path.size(); i += step) {
    const double f = (d.track_cm[i] - colour.lo) / (colour.hi - colour.lo);
    const int b = std::clamp(static_cast<int>(f * kColourBins), 0, kColourBins - 1);
    const Px at = p.at(path[i].x_m, path[i].y_m);
    if (b != bin && !run.empty()) {
      run.push_back(at);  // joined to the next run: no gaps in the line
      svgPolyline(out, run,
                  "stroke=\"" + viridis((bin + 0.5) / kColourBins) +
                      "\" stroke-width=\"2.5\" stroke-linejoin=\"round\"");
      run.clear();
    }
    bin = b;
    run.push_back(at);
  }
  svgPolyline(out, run,
              "stroke=\"" + viridis((bin + 0.5) / kColourBins) +
                  "\" stroke-width=\"2.5\" stroke-linejoin=\"round\"");
}

std::vector<Px> pixels(const Panel& p, const std::vector<Pose2>& v, std::size_t step) {
  std::vector<Px> out;
  for (std::size_t i = 0; i < v.size(); i += step) out.push_back(p.at(v[i].x_m, v[i].y_m));
  return out;
}

std::string magnifiedLabel(double k) {
  if (k <= 1.0) return "ground truth (colour: cross-track error)";
  char buf[96];
  std::snprintf(buf, sizeof buf, "ground truth, deviation x%.0f (colour: cross-track error)", k);
  return buf;
}

}  // namespace

double deviationScale(double max_deviation_m, double route_size_m) {
  if (!(max_deviation_m > 0.0) || !(route_size_m > 0.0)) return 1.0;
  const double target = 0.1 * route_size_m / max_deviation_m;
  if (target <= 1.0) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(target)));
  double k = decade;
  for (double m : {2.0, 5.0}) {
    if (m * decade <= target) k = m * decade;
  }
  return std::min(k, 1000.0);
}

void drawPathPanel(std::string& out, const Box& box, const std::vector<RunRow>& rows,
                   const std::vector<Pose2>& route, const PlotData& d, bool has_truth) {
  const Panel sized = pathPanel(box, route, route);
  const double k = has_truth ? deviationScale(d.max_track_cm / 100.0,
                                              std::max(sized.x.hi - sized.x.lo, 0.1) / 1.12)
                             : 1.0;
  const std::vector<Pose2> path = drawnPath(rows, d, has_truth, k);
  const Panel p = pathPanel(box, route, path);
  std::vector<LegendEntry> legend{{"route (reference)", kRouteStyle}};
  legend.push_back(has_truth ? LegendEntry{magnifiedLabel(k),
                                           "stroke=\"" + viridis(0.55) + "\" stroke-width=\"2.5\""}
                             : LegendEntry{"estimate (no ground truth)", kEstimateStyle});
  legend.push_back({"start", kStartStyle, "circle"});
  legend.push_back({"waypoint", kWaypointStyle, "square"});
  drawAxes(out, p, "path (route frame)", legendRows(p, legend));
  drawLegend(out, p, legend);
  beginClip(out, p, "clip-path-panel");
  svgPolyline(out, pixels(p, route, 1), kRouteStyle);
  for (std::size_t i = 1; i < route.size(); ++i)
    svgMarker(out, p.at(route[i].x_m, route[i].y_m), "square", 3.0, kWaypointStyle);
  const Axis colour =
      enclosingAxis(0.0, std::max(d.max_track_cm, 1e-3), 7, "cross-track error [cm]");
  if (has_truth) {
    drawColouredPath(out, p, path, d, colour);
  } else {
    svgPolyline(out, pixels(p, path, path.size() / 3000 + 1), kEstimateStyle);
  }
  svgMarker(out, p.at(route.front().x_m, route.front().y_m), "circle", 5.0, kStartStyle);
  endClip(out);
  if (has_truth) drawColourBar(out, Box{box.x + box.w + 14, box.y, 14, box.h}, colour);
}

}  // namespace cli
}  // namespace omni
