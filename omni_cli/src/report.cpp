#include "omni_cli/report.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "omni_core/angles.hpp"
#include "omni_core/units.hpp"

namespace omni {
namespace cli {

namespace {

std::string testKey(const RunResult& r) {
  const std::string stem = std::filesystem::path(r.file).stem().string();
  const struct {
    const char* key;
    const char* name;
  } tests[] = {{"square", "paper-square"},
               {"triangle", "paper-triangle"},
               {"centered_turn", "paper-centered-turn"},
               {"drive_forward", "paper-drive-forward"}};
  for (const auto& t : tests) {
    if (stem == t.key || r.name == t.name) return t.key;
  }
  return "";
}

std::string cm(double m, int prec = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << mToCm(m);
  return s.str();
}

std::string num(double v, int prec) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

/// The metric of the worst trial (largest value).
double worst(const FileResults& f, const std::function<double(const RunResult&)>& get) {
  double w = get(f.trials[0]);
  for (const RunResult& r : f.trials) w = std::max(w, get(r));
  return w;
}

double mean(const FileResults& f, const std::function<double(const RunResult&)>& get) {
  double s = 0.0;
  for (const RunResult& r : f.trials) s += get(r);
  return s / static_cast<double>(f.trials.size());
}

void objectBody(std::ostream& o, const RunResult& r, const std::string& indent,
                bool more_follows = false) {
  auto kv = [&](const char* k, const std::string& v, bool comma = true) {
    o << indent << "\"" << k << "\": " << v << (comma ? ",\n" : "\n");
  };
  kv("name", jsonString(r.name));
  kv("file", jsonString(r.file));
  kv("mode", jsonString(r.mode));
  kv("backend", jsonString(r.backend));
  kv("noise", jsonString(r.noise));
  kv("seed", std::to_string(r.seed));
  kv("estimator", jsonString(r.estimator));
  kv("ground_truth", r.has_truth ? "true" : "false");
  kv("reached", r.reached ? "true" : "false");
  kv("waypoints_reached", std::to_string(r.waypoints_reached));
  kv("waypoints", std::to_string(r.waypoints));
  kv("final_position_error_m", jsonNumber(r.final_position_error_m));
  kv("final_heading_error_deg", jsonNumber(r.final_heading_error_deg));
  kv("max_cross_track_error_m", jsonNumber(r.max_cross_track_error_m));
  kv("rms_cross_track_error_m", jsonNumber(r.rms_cross_track_error_m));
  kv("max_abs_error_x_m", jsonNumber(r.max_abs_error_x_m));
  kv("max_abs_error_y_m", jsonNumber(r.max_abs_error_y_m));
  kv("odometry_drift_m", jsonNumber(r.odometry_drift_m));
  kv("odometry_drift_percent",
     jsonNumber(r.distance_travelled_m > 0 ? 100.0 * r.odometry_drift_m / r.distance_travelled_m
                                           : 0.0));
  kv("odometry_drift_heading_deg", jsonNumber(r.odometry_drift_heading_deg));
  kv("other_estimator_drift_m", jsonNumber(r.other_odometry_drift_m));
  kv("final_x_m", jsonNumber(r.final_truth.x_m));
  kv("final_y_m", jsonNumber(r.final_truth.y_m));
  kv("final_heading_deg", jsonNumber(radToDeg(r.final_truth.yaw_rad)));
  kv("distance_travelled_m", jsonNumber(r.distance_travelled_m));
  kv("sim_time_s", jsonNumber(r.sim_time_s));
  kv("wall_time_s", jsonNumber(r.wall_time_s));
  kv("samples_received", std::to_string(r.link.samples_received));
  kv("link_fault", r.link.fault ? "true" : "false");
  std::string counters = "{";
  for (int i = 0; i < r.link.num_counters; ++i) {
    counters += std::string(i ? ", " : "") + jsonString(r.link.counters[i].name) + ": " +
                std::to_string(r.link.counters[i].value);
  }
  kv("link_counters", counters + "}");
  kv("samples_lost", std::to_string(r.link.samples_lost), more_follows);
}

}  // namespace

std::optional<PaperFigures> paperFiguresFor(const RunResult& r) {
  const std::string k = testKey(r);
  if (k == "square") {
    return PaperFigures{
        k, 0.104, 0.1224, std::hypot(0.1127, 0.103), std::nullopt, "stopped at (-11.27, -10.3) cm"};
  }
  if (k == "triangle") {
    return PaperFigures{
        k, 0.221, 0.123, std::hypot(0.056, 0.101), std::nullopt, "stopped at (-5.6, -10.1) cm"};
  }
  if (k == "centered_turn") {
    return PaperFigures{k,    std::nullopt, std::nullopt,
                        0.01, 4.0,          "1 cm in the text, 4.2 cm in the conclusion"};
  }
  if (k == "drive_forward") {
    return PaperFigures{
        k, 0.05, 0.02, std::hypot(0.05, 0.02), std::nullopt, "5 cm in x, 2 cm in y"};
  }
  return std::nullopt;
}

void printReport(std::ostream& o, const std::vector<FileResults>& files) {
  for (const FileResults& f : files) {
    const RunResult& r = f.first();
    const bool many = f.trials.size() > 1;
    o << "\n" << r.name << "  (" << r.file << ")\n";
    o << "  mode " << r.mode << ", backend " << r.backend << ", noise " << r.noise << ", estimator "
      << r.estimator << ", seed " << r.seed;
    if (many) o << ".." << f.trials.back().seed << " (" << f.trials.size() << " trials)";
    o << "\n";
    int reached = 0;
    for (const RunResult& t : f.trials) reached += t.reached ? 1 : 0;
    if (many) {
      o << "  reached every waypoint: " << reached << " of " << f.trials.size() << " trials\n";
    } else {
      o << "  reached every waypoint: " << (r.reached ? "yes" : "NO") << " (" << r.waypoints_reached
        << " of " << r.waypoints << ")\n";
    }
    if (!r.has_truth)
      o << "  (no ground truth on this backend: errors are against the robot's own estimate)\n";
    if (r.backend != "sim" || r.link.samples_lost > 0 || r.link.fault) {
      o << "  link: " << r.link.samples_received << " samples received, " << r.link.samples_lost
        << " lost" << (r.link.fault ? ", FAULT" : "")
        << (r.link.message.empty() ? std::string() : "; " + r.link.message) << "\n";
      if (r.link.num_counters > 0) {
        o << "  link counters:";
        for (int i = 0; i < r.link.num_counters; ++i) {
          o << (i % 4 == 0 ? "\n    " : ", ") << r.link.counters[i].name << " "
            << r.link.counters[i].value;
        }
        o << "\n";
      }
    }
    const std::optional<PaperFigures> p = paperFiguresFor(r);
    auto paperCm = [&](const std::optional<double>& v) { return v ? cm(*v, 2) : std::string("-"); };
    o << "                                   " << (many ? "   mean    worst" : "   this run")
      << "    paper\n";
    auto row = [&](const char* label, const std::function<double(const RunResult&)>& get,
                   const std::string& unit, const std::string& paper, int prec) {
      o << "  " << std::left << std::setw(33) << label << std::right;
      if (many) {
        o << std::setw(7) << num(mean(f, get), prec) << std::setw(9) << num(worst(f, get), prec);
      } else {
        o << std::setw(11) << num(get(r), prec);
      }
      o << std::setw(9) << paper << "  " << unit << "\n";
    };
    row(
        "max cross-track error",
        [](const RunResult& t) { return mToCm(t.max_cross_track_error_m); }, "cm", "-", 2);
    row(
        "rms cross-track error",
        [](const RunResult& t) { return mToCm(t.rms_cross_track_error_m); }, "cm", "-", 2);
    row(
        "max |error| along x", [](const RunResult& t) { return mToCm(t.max_abs_error_x_m); }, "cm",
        p ? paperCm(p->max_abs_error_x_m) : "-", 2);
    row(
        "max |error| along y", [](const RunResult& t) { return mToCm(t.max_abs_error_y_m); }, "cm",
        p ? paperCm(p->max_abs_error_y_m) : "-", 2);
    row(
        "final position error", [](const RunResult& t) { return mToCm(t.final_position_error_m); },
        "cm", p ? paperCm(p->final_position_error_m) : "-", 2);
    row(
        "final heading error", [](const RunResult& t) { return t.final_heading_error_deg; }, "deg",
        p && p->final_heading_error_deg ? num(*p->final_heading_error_deg, 1) : "-", 3);
    row(
        "odometry drift (estimate - truth)",
        [](const RunResult& t) { return mToCm(t.odometry_drift_m); }, "cm", "-", 2);
    row(
        "  as % of distance travelled",
        [](const RunResult& t) {
          return t.distance_travelled_m > 0 ? 100.0 * t.odometry_drift_m / t.distance_travelled_m
                                            : 0.0;
        },
        "%", "-", 3);
    row(
        r.estimator == "paper" ? "  our estimator on the same run"
                               : "  paper's eq. 13-19 on the same run",
        [](const RunResult& t) { return mToCm(t.other_odometry_drift_m); }, "cm", "-", 2);
    row(
        "distance travelled", [](const RunResult& t) { return t.distance_travelled_m; }, "m", "-",
        3);
    row(
        "simulated time", [](const RunResult& t) { return t.sim_time_s; }, "s", "-", 2);
    row(
        "wall time", [](const RunResult& t) { return t.wall_time_s; }, "s", "-", 3);
    if (p && !p->note.empty()) o << "  paper: " << p->note << "\n";
  }
}

void printJson(std::ostream& o, const std::vector<FileResults>& files) {
  const bool array = files.size() > 1;
  if (array) o << "[\n";
  for (std::size_t i = 0; i < files.size(); ++i) {
    const FileResults& f = files[i];
    const std::string ind = array ? "    " : "  ";
    o << (array ? "  {\n" : "{\n");
    if (f.trials.size() == 1) {
      objectBody(o, f.first(), ind);
    } else {
      // Worst trial per metric, so a threshold check on these keys is conservative.
      RunResult w = f.first();
      w.reached = std::all_of(f.trials.begin(), f.trials.end(),
                              [](const RunResult& t) { return t.reached; });
      for (const RunResult& t : f.trials) {
        w.final_position_error_m = std::max(w.final_position_error_m, t.final_position_error_m);
        w.final_heading_error_deg = std::max(w.final_heading_error_deg, t.final_heading_error_deg);
        w.max_cross_track_error_m = std::max(w.max_cross_track_error_m, t.max_cross_track_error_m);
        w.rms_cross_track_error_m = std::max(w.rms_cross_track_error_m, t.rms_cross_track_error_m);
        w.max_abs_error_x_m = std::max(w.max_abs_error_x_m, t.max_abs_error_x_m);
        w.max_abs_error_y_m = std::max(w.max_abs_error_y_m, t.max_abs_error_y_m);
        w.odometry_drift_m = std::max(w.odometry_drift_m, t.odometry_drift_m);
        w.other_odometry_drift_m = std::max(w.other_odometry_drift_m, t.other_odometry_drift_m);
        w.wall_time_s = std::max(w.wall_time_s, t.wall_time_s);
      }
      objectBody(o, w, ind, true);
      o << ind << "\"trial_count\": " << f.trials.size() << ",\n" << ind << "\"trials\": [\n";
      for (std::size_t t = 0; t < f.trials.size(); ++t) {
        o << ind << "  {\n";
        objectBody(o, f.trials[t], ind + "    ");
        o << ind << "  }" << (t + 1 < f.trials.size() ? "," : "") << "\n";
      }
      o << ind << "]\n";
    }
    o << (array ? "  }" : "}") << (i + 1 < files.size() ? "," : "") << "\n";
  }
  if (array) o << "]\n";
}

std::string jsonString(const std::string& v) {
  std::string o = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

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
