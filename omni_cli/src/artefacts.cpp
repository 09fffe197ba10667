// The artefacts of `omni run --out`: each trial's CSV, streamed while it
// runs, and the SVG plot of a file's first trial.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "omni_cli/report.hpp"

#include "omni_core/angles.hpp"
#include "omni_core/units.hpp"

namespace omni {
namespace cli {

std::string artefactStem(const std::string& route_name) {
  std::string base = route_name.empty() ? std::string("route") : route_name;
  for (char& c : base) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '_';
  }
  return base;
}

namespace {

/// One line of text for a comment: control characters become spaces.
std::string oneLine(const std::string& s) {
  std::string o = s;
  for (char& c : o) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return o;
}

std::string xmlText(const std::string& s) {
  std::string o;
  for (char c : oneLine(s)) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&apos;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

void appendNumber(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  out += buf;
}

}  // namespace

CsvArtefact::CsvArtefact(const std::string& path, const RunResult& r) : file_(path) {
  file_.write("# " + oneLine(r.name) + ": mode " + r.mode + ", noise " + oneLine(r.noise) +
              ", seed " + std::to_string(r.seed) + ", estimator " + r.estimator +
              "; route frame, metres, degrees, rad/s\n");
  // tracking_error_m: |true position - the moving reference point| (the
  // report's cross-track error is to the nearest point of the polyline).
  file_.write(
      "t_s,ref_x_m,ref_y_m,ref_heading_deg,true_x_m,true_y_m,true_heading_deg,est_x_m,est_y_m,"
      "est_heading_deg,other_est_x_m,other_est_y_m,other_est_heading_deg,"
      "setpoint1_rad_s,setpoint2_rad_s,setpoint3_rad_s,setpoint4_rad_s,"
      "speed1_rad_s,speed2_rad_s,speed3_rad_s,speed4_rad_s,tracking_error_m\n");
  buf_.reserve(1 << 16);
}

void CsvArtefact::add(const RunRow& row) {
  const double values[] = {row.t_s,
                           row.reference.x_m,
                           row.reference.y_m,
                           radToDeg(row.reference.yaw_rad),
                           row.truth.x_m,
                           row.truth.y_m,
                           radToDeg(row.truth.yaw_rad),
                           row.estimate.x_m,
                           row.estimate.y_m,
                           radToDeg(row.estimate.yaw_rad),
                           row.other_estimate.x_m,
                           row.other_estimate.y_m,
                           radToDeg(row.other_estimate.yaw_rad)};
  bool first = true;
  for (double v : values) {
    if (!first) buf_ += ',';
    first = false;
    appendNumber(buf_, v);
  }
  for (double v : row.setpoint_rad_s) {
    buf_ += ',';
    appendNumber(buf_, v);
  }
  for (double v : row.wheel_speed_rad_s) {
    buf_ += ',';
    appendNumber(buf_, v);
  }
  buf_ += ',';
  appendNumber(buf_,
               std::hypot(row.truth.x_m - row.reference.x_m, row.truth.y_m - row.reference.y_m));
  buf_ += '\n';
  if (buf_.size() > (1 << 15)) {
    file_.write(buf_);
    buf_.clear();
  }
}

std::string CsvArtefact::close() {
  file_.write(buf_);
  buf_.clear();
  file_.commit();
  return file_.path();
}

namespace {

/// A plot panel: data bounds mapped onto a pixel box (y up).
struct Panel {
  double x0, y0, w, h;                // pixel box
  double min_x, max_x, min_y, max_y;  // data bounds
  double px(double x) const { return x0 + (x - min_x) / (max_x - min_x) * w; }
  double py(double y) const { return y0 + h - (y - min_y) / (max_y - min_y) * h; }
};

void grow(double& lo, double& hi) {
  if (!(hi > lo)) {
    lo -= 1.0;
    hi += 1.0;
  }
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
}

/// Polyline of at most ~2000 points (every k-th sample).
template <class X, class Y>
std::string polyline(const Panel& p, const std::vector<RunRow>& rows, X x, Y y, const char* style) {
  std::string s = "<polyline fill=\"none\" " + std::string(style) + " points=\"";
  const std::size_t step = rows.size() / 2000 + 1;
  for (std::size_t i = 0; i < rows.size(); i += step) {
    appendNumber(s, p.px(x(rows[i])));
    s += ',';
    appendNumber(s, p.py(y(rows[i])));
    s += ' ';
  }
  return s + "\"/>\n";
}

std::string axes(const Panel& p, const std::string& title, const std::string& xlabel,
                 const std::string& ylabel) {
  std::string s;
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"#444\"/>\n"
      "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" font-size=\"14\">%s</text>\n"
      "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%s</text>\n"
      "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" transform=\"rotate(-90 %.1f "
      "%.1f)\">%s</text>\n",
      p.x0, p.y0, p.w, p.h, p.x0 + p.w / 2, p.y0 - 8, title.c_str(), p.x0 + p.w / 2,
      p.y0 + p.h + 34, xlabel.c_str(), p.x0 - 44, p.y0 + p.h / 2, p.x0 - 44, p.y0 + p.h / 2,
      ylabel.c_str());
  s += buf;
  for (int i = 0; i <= 4; ++i) {
    const double fx = p.min_x + (p.max_x - p.min_x) * i / 4.0;
    const double fy = p.min_y + (p.max_y - p.min_y) * i / 4.0;
    std::snprintf(
        buf, sizeof buf,
        "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" font-size=\"11\">%.3g</text>\n"
        "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\" font-size=\"11\">%.3g</text>\n",
        p.px(fx), p.y0 + p.h + 16, fx, p.x0 - 4, p.py(fy) + 4, fy);
    s += buf;
  }
  return s;
}

double estimateErrorCm(const RunRow& r) {
  return mToCm(std::hypot(r.estimate.x_m - r.truth.x_m, r.estimate.y_m - r.truth.y_m));
}
double trackingErrorCm(const RunRow& r) {
  return mToCm(std::hypot(r.truth.x_m - r.reference.x_m, r.truth.y_m - r.reference.y_m));
}

}  // namespace

std::string writeSvgPlot(const std::string& path, const RunResult& run,
                         const std::vector<RunRow>& rows) {
  OutputFile out(path);
  std::string s =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"1200\" height=\"560\" viewBox=\"0 0 1200 "
      "560\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"1200\" height=\"560\" "
      "fill=\"white\"/>\n";
  s += "<text x=\"600\" y=\"22\" text-anchor=\"middle\" font-size=\"16\">" +
       xmlText(run.name + " (" + run.mode + ", noise " + run.noise + ", estimator " +
               run.estimator + ")") +
       "</text>\n";
  if (!rows.empty()) {
    // Left: the path in the route frame, equal scales on both axes.
    Panel a{80, 60, 440, 420, 0, 0, 0, 0};
    a.min_x = a.max_x = mToCm(rows[0].reference.x_m);
    a.min_y = a.max_y = mToCm(rows[0].reference.y_m);
    for (const RunRow& r : rows) {
      for (const Pose2& q : {r.reference, r.truth, r.estimate}) {
        a.min_x = std::min(a.min_x, mToCm(q.x_m));
        a.max_x = std::max(a.max_x, mToCm(q.x_m));
        a.min_y = std::min(a.min_y, mToCm(q.y_m));
        a.max_y = std::max(a.max_y, mToCm(q.y_m));
      }
    }
    grow(a.min_x, a.max_x);
    grow(a.min_y, a.max_y);
    const double span = std::max(a.max_x - a.min_x, (a.max_y - a.min_y) * a.w / a.h);
    const double cx = 0.5 * (a.min_x + a.max_x), cy = 0.5 * (a.min_y + a.max_y);
    a.min_x = cx - span / 2;
    a.max_x = cx + span / 2;
    a.min_y = cy - span * a.h / a.w / 2;
    a.max_y = cy + span * a.h / a.w / 2;
    s += axes(a, "path (route frame)", "x [cm]", "y [cm]");
    const auto rx = [](const RunRow& r) { return mToCm(r.reference.x_m); };
    const auto ry = [](const RunRow& r) { return mToCm(r.reference.y_m); };
    const auto tx = [](const RunRow& r) { return mToCm(r.truth.x_m); };
    const auto ty = [](const RunRow& r) { return mToCm(r.truth.y_m); };
    const auto ex = [](const RunRow& r) { return mToCm(r.estimate.x_m); };
    const auto ey = [](const RunRow& r) { return mToCm(r.estimate.y_m); };
    s +=
        polyline(a, rows, rx, ry, "stroke=\"#888888\" stroke-width=\"2\" stroke-dasharray=\"6 4\"");
    s += polyline(a, rows, tx, ty, "stroke=\"#1f77b4\" stroke-width=\"2\"");
    s += polyline(a, rows, ex, ey, "stroke=\"#d62728\" stroke-width=\"1\"");
    // Right: errors over time.
    Panel b{680, 60, 480, 420, rows.front().t_s, rows.back().t_s, 0.0, 0.0};
    for (const RunRow& r : rows)
      b.max_y = std::max({b.max_y, estimateErrorCm(r), trackingErrorCm(r)});
    grow(b.min_x, b.max_x);
    b.max_y = b.max_y > 0.0 ? 1.05 * b.max_y : 1.0;
    s += axes(b, "error over time", "t [s]", "[cm]");
    const auto t = [](const RunRow& r) { return r.t_s; };
    s += polyline(b, rows, t, trackingErrorCm, "stroke=\"#1f77b4\" stroke-width=\"2\"");
    s += polyline(b, rows, t, estimateErrorCm, "stroke=\"#d62728\" stroke-width=\"1\"");
  }
  s += "<g font-size=\"12\">"
       "<line x1=\"300\" y1=\"535\" x2=\"330\" y2=\"535\" stroke=\"#888888\" stroke-width=\"2\" "
       "stroke-dasharray=\"6 4\"/>"
       "<text x=\"335\" y=\"539\">reference</text>"
       "<line x1=\"430\" y1=\"535\" x2=\"460\" y2=\"535\" stroke=\"#1f77b4\" stroke-width=\"2\"/>"
       "<text x=\"465\" y=\"539\">actual (ground truth); right: |actual - reference|</text>"
       "<line x1=\"760\" y1=\"535\" x2=\"790\" y2=\"535\" stroke=\"#d62728\" stroke-width=\"1\"/>"
       "<text x=\"795\" y=\"539\">estimate; right: |estimate - actual|</text></g>\n</svg>\n";
  out.write(s);
  out.commit();
  return path;
}

}  // namespace cli
}  // namespace omni
