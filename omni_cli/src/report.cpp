#include "omni_cli/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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
  std::ostringstream s;
  s << std::setprecision(9) << v;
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
  kv("odometry_drift_percent", jsonNumber(r.distance_travelled_m > 0 ? 100.0 * r.odometry_drift_m / r.distance_travelled_m : 0.0));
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
    return PaperFigures{k, 0.104, 0.1224, std::hypot(0.1127, 0.103), std::nullopt,
                        "stopped at (-11.27, -10.3) cm"};
  }
  if (k == "triangle") {
    return PaperFigures{k, 0.221, 0.123, std::hypot(0.056, 0.101), std::nullopt,
                        "stopped at (-5.6, -10.1) cm"};
  }
  if (k == "centered_turn") {
    return PaperFigures{k, std::nullopt, std::nullopt, 0.01, 4.0,
                        "1 cm in the text, 4.2 cm in the conclusion"};
  }
  if (k == "drive_forward") {
    return PaperFigures{k, 0.05, 0.02, std::hypot(0.05, 0.02), std::nullopt,
                        "5 cm in x, 2 cm in y"};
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
    if (!r.has_truth) o << "  (no ground truth on this backend: errors are against the robot's own estimate)\n";
    if (r.backend != "sim" || r.link.samples_lost > 0 || r.link.fault) {
      o << "  link: " << r.link.samples_received << " samples received, " << r.link.samples_lost
        << " lost" << (r.link.fault ? ", FAULT" : "")
        << (r.link.message.empty() ? std::string() : "; " + r.link.message) << "\n";
      if (r.link.num_counters > 0) {
        o << "  link counters:";
        for (int i = 0; i < r.link.num_counters; ++i) {
          o << (i % 4 == 0 ? "\n    " : ", ") << r.link.counters[i].name << " " << r.link.counters[i].value;
        }
        o << "\n";
      }
    }
    const std::optional<PaperFigures> p = paperFiguresFor(r);
    auto paperCm = [&](const std::optional<double>& v) { return v ? cm(*v, 2) : std::string("-"); };
    o << "                                   " << (many ? "   mean    worst" : "   this run") << "    paper\n";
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
    row("max cross-track error", [](const RunResult& t) { return mToCm(t.max_cross_track_error_m); },
        "cm", "-", 2);
    row("rms cross-track error", [](const RunResult& t) { return mToCm(t.rms_cross_track_error_m); },
        "cm", "-", 2);
    row("max |error| along x", [](const RunResult& t) { return mToCm(t.max_abs_error_x_m); }, "cm",
        p ? paperCm(p->max_abs_error_x_m) : "-", 2);
    row("max |error| along y", [](const RunResult& t) { return mToCm(t.max_abs_error_y_m); }, "cm",
        p ? paperCm(p->max_abs_error_y_m) : "-", 2);
    row("final position error", [](const RunResult& t) { return mToCm(t.final_position_error_m); },
        "cm", p ? paperCm(p->final_position_error_m) : "-", 2);
    row("final heading error", [](const RunResult& t) { return t.final_heading_error_deg; }, "deg",
        p && p->final_heading_error_deg ? num(*p->final_heading_error_deg, 1) : "-", 3);
    row("odometry drift (estimate - truth)", [](const RunResult& t) { return mToCm(t.odometry_drift_m); },
        "cm", "-", 2);
    row("  as % of distance travelled",
        [](const RunResult& t) {
          return t.distance_travelled_m > 0 ? 100.0 * t.odometry_drift_m / t.distance_travelled_m : 0.0;
        },
        "%", "-", 3);
    row(r.estimator == "paper" ? "  our estimator on the same run" : "  paper's eq. 13-19 on the same run",
        [](const RunResult& t) { return mToCm(t.other_odometry_drift_m); }, "cm", "-", 2);
    row("distance travelled", [](const RunResult& t) { return t.distance_travelled_m; }, "m", "-", 3);
    row("simulated time", [](const RunResult& t) { return t.sim_time_s; }, "s", "-", 2);
    row("wall time", [](const RunResult& t) { return t.wall_time_s; }, "s", "-", 3);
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
      w.reached = std::all_of(f.trials.begin(), f.trials.end(), [](const RunResult& t) { return t.reached; });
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

std::vector<std::string> writeArtefacts(const std::string& dir, const FileResults& f) {
  namespace fs = std::filesystem;
  std::vector<std::string> written;
  fs::create_directories(dir);
  const RunResult& first = f.first();
  std::string base = first.name;
  for (char& c : base) if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '_';
  for (const RunResult& r : f.trials) {
    const std::string stem = f.trials.size() > 1 ? base + "-seed" + std::to_string(r.seed) : base;
    const std::string csv = (fs::path(dir) / (stem + ".csv")).string();
    std::ofstream c(csv);
    c << "# " << r.name << ": mode " << r.mode << ", noise " << r.noise << ", seed " << r.seed
      << ", estimator " << r.estimator << "; route frame, metres, degrees, rad/s\n";
    c << "t_s,ref_x_m,ref_y_m,ref_heading_deg,true_x_m,true_y_m,true_heading_deg,est_x_m,est_y_m,"
         "est_heading_deg,other_est_x_m,other_est_y_m,other_est_heading_deg,"
         "setpoint1_rad_s,setpoint2_rad_s,setpoint3_rad_s,setpoint4_rad_s,"
         "speed1_rad_s,speed2_rad_s,speed3_rad_s,speed4_rad_s,tracking_error_m\n";
    // tracking_error_m: |true position - the moving reference point| (the
    // report's cross-track error is to the nearest point of the polyline).
    c << std::setprecision(7);
    for (const RunRow& row : r.rows) {
      c << row.t_s << ',' << row.reference.x_m << ',' << row.reference.y_m << ','
        << radToDeg(row.reference.yaw_rad) << ',' << row.truth.x_m << ',' << row.truth.y_m << ','
        << radToDeg(row.truth.yaw_rad) << ',' << row.estimate.x_m << ',' << row.estimate.y_m << ','
        << radToDeg(row.estimate.yaw_rad) << ',' << row.other_estimate.x_m << ','
        << row.other_estimate.y_m << ',' << radToDeg(row.other_estimate.yaw_rad);
      for (double v : row.setpoint_rad_s) c << ',' << v;
      for (double v : row.wheel_speed_rad_s) c << ',' << v;
      c << ',' << std::hypot(row.truth.x_m - row.reference.x_m, row.truth.y_m - row.reference.y_m)
        << '\n';
    }
    written.push_back(csv);
  }
  // Plot with gnuplot (a well-kept plotting program) when it is installed.
  const std::string csv0 = written.front();
  const std::string svg = (fs::path(dir) / (base + ".svg")).string();
  const std::string gp = (fs::path(dir) / (base + ".gp")).string();
  {
    std::ofstream g(gp);
    g << "set terminal svg size 1200,560 dynamic font 'sans,12'\n"
      << "set output '" << svg << "'\n"
      << "set datafile separator ','\n"
      << "set multiplot layout 1,2 title '" << first.name << " (" << first.mode << ", noise "
      << first.noise << ", estimator " << first.estimator << ")'\n"
      << "set title 'path (route frame)'\nset xlabel 'x [cm]'\nset ylabel 'y [cm]'\n"
      << "set size ratio -1\nset grid\nset key outside bottom center horizontal\n"
      << "plot '" << csv0 << "' using ($2*100):($3*100) with lines lw 2 dt 2 lc rgb '#888888' title 'reference', "
      << "'' using ($5*100):($6*100) with lines lw 2 lc rgb '#1f77b4' title 'actual (ground truth)', "
      << "'' using ($8*100):($9*100) with lines lw 1 lc rgb '#d62728' title 'estimate'\n"
      << "set size noratio\nset title 'error over time'\nset xlabel 't [s]'\nset ylabel '[cm]'\n"
      << "set key outside bottom center horizontal\n"
      << "plot '" << csv0 << "' using 1:($22*100) with lines lw 2 lc rgb '#1f77b4' title '|actual - reference|', "
      << "'' using 1:(sqrt(($8-$5)**2+($9-$6)**2)*100) with lines lw 1 lc rgb '#d62728' title '|estimate - actual|'\n"
      << "unset multiplot\n";
  }
  written.push_back(gp);
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    const std::string cmd = "gnuplot '" + gp + "' 2>/dev/null";
    if (std::system(cmd.c_str()) == 0) written.push_back(svg);
  }
  return written;
}

}  // namespace cli
}  // namespace omni
