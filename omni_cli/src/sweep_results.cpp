#include "sweep_results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

#include "omni_cli/report.hpp"
#include "omni_config/yaml_file.hpp"

namespace omni {
namespace cli {

SweepRun sweepRun(std::size_t index, const RunResult& r) {
  SweepRun s;
  s.index = index;
  s.seed = r.seed;
  s.reached = r.reached;
  s.max_cross_track_error_m = r.max_cross_track_error_m;
  s.final_position_error_m = r.final_position_error_m;
  s.final_heading_error_deg = r.final_heading_error_deg;
  s.odometry_drift_m = r.odometry_drift_m;
  return s;
}

SweepResults sweepHeader(const SweepGrid& g, const std::vector<Route>& routes) {
  SweepResults r;
  r.fingerprint = g.fingerprint;
  r.first_seed = g.first_seed;
  r.seed_count = g.seed_count;
  for (std::size_t c = 0; c < g.cellCount(); ++c) {
    const CellIndex i = cellIndex(g, c);
    r.cells.push_back(SweepCell{routes[i.route].name, g.route_labels[i.route],
                                g.robots[i.robot].name, g.controls[i.control].name,
                                g.noise_labels[i.noise]});
  }
  return r;
}

// ---- raw results (a shard's file) ----

void writeSweepRuns(std::ostream& o, const SweepResults& r, const std::string& shard) {
  o << "{\n  \"omni_sweep_runs\": 1,\n  \"fingerprint\": " << jsonString(r.fingerprint)
    << ",\n  \"shard\": " << jsonString(shard) << ",\n  \"seeds\": {\"first\": " << r.first_seed
    << ", \"count\": " << r.seed_count << "},\n  \"cells\": [\n";
  for (std::size_t c = 0; c < r.cells.size(); ++c) {
    const SweepCell& s = r.cells[c];
    o << "    {\"route\": " << jsonString(s.route)
      << ", \"route_file\": " << jsonString(s.route_file) << ", \"robot\": " << jsonString(s.robot)
      << ", \"control\": " << jsonString(s.control) << ", \"noise\": " << jsonString(s.noise) << "}"
      << (c + 1 < r.cells.size() ? ",\n" : "\n");
  }
  o << "  ],\n  \"runs\": [\n";
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const SweepRun& s = r.runs[i];
    o << "    {\"run\": " << s.index << ", \"seed\": " << s.seed
      << ", \"reached\": " << (s.reached ? "true" : "false")
      << ", \"max_cross_track_error_m\": " << jsonNumber(s.max_cross_track_error_m)
      << ", \"final_position_error_m\": " << jsonNumber(s.final_position_error_m)
      << ", \"final_heading_error_deg\": " << jsonNumber(s.final_heading_error_deg)
      << ", \"odometry_drift_m\": " << jsonNumber(s.odometry_drift_m) << "}"
      << (i + 1 < r.runs.size() ? ",\n" : "\n");
  }
  o << "  ]\n}\n";
}

SweepResults readSweepRuns(const std::string& file) {
  config::Section root = config::Section::load(file);
  root.allowOnly({"omni_sweep_runs", "fingerprint", "shard", "seeds", "cells", "runs"});
  root.integer("omni_sweep_runs", 1, 1);
  SweepResults r;
  r.fingerprint = root.text("fingerprint");
  root.text("shard");  // for the reader; coverage is checked run by run
  config::Section seeds = root.section("seeds");
  r.first_seed = seeds.integer("first", 0, 1000000000);
  r.seed_count = seeds.integer("count", 1, kMaxSweepSeeds);
  for (config::Section& c : root.list("cells", 1, kMaxSweepEntries * kMaxSweepEntries)) {
    r.cells.push_back(SweepCell{c.text("route"), c.text("route_file"), c.text("robot"),
                                c.text("control"), c.text("noise")});
    c.finish();
  }
  const int max_run = static_cast<int>(std::min<std::size_t>(r.runCount(), 1U << 30)) - 1;
  for (config::Section& s : root.list("runs", 0, r.runCount())) {
    SweepRun run;
    run.index = static_cast<std::size_t>(s.integer("run", 0, max_run));
    const int seed = r.first_seed + static_cast<int>(run.index % r.seed_count);
    run.seed = static_cast<std::uint64_t>(s.integer("seed", seed, seed));
    run.reached = s.boolean("reached");
    run.max_cross_track_error_m = s.number("max_cross_track_error_m");
    run.final_position_error_m = s.number("final_position_error_m");
    run.final_heading_error_deg = s.number("final_heading_error_deg");
    run.odometry_drift_m = s.number("odometry_drift_m");
    s.finish();
    r.runs.push_back(run);
  }
  root.finish();
  return r;
}

// ---- the report ----

namespace {

/// Mean, 95th percentile (nearest rank: the ceil(0.95 n)-th smallest) and
/// worst of one metric over a cell's seeds.
struct Summary {
  double mean = 0.0, p95 = 0.0, worst = 0.0;
};

Summary summarise(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  double sum = 0.0;
  for (const double x : v) sum += x;  // in seed order: the same sum whatever the sharding
  s.mean = sum / static_cast<double>(v.size());
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size())));
  s.p95 = v[std::max<std::size_t>(rank, 1) - 1];
  s.worst = v.back();
  return s;
}

struct CellReport {
  const SweepCell* cell = nullptr;
  int runs = 0;
  int not_reached = 0;
  Summary cross_track_cm, position_cm, heading_deg, drift_cm;
};

constexpr const char* kMetricKeys[4] = {"max_cross_track_cm", "final_position_error_cm",
                                        "final_heading_error_deg", "odometry_drift_cm"};

const Summary& metric(const CellReport& c, int m) {
  const Summary* all[4] = {&c.cross_track_cm, &c.position_cm, &c.heading_deg, &c.drift_cm};
  return *all[m];
}

std::vector<CellReport> cellReports(const SweepResults& r) {
  std::vector<CellReport> out;
  const auto n = static_cast<std::size_t>(r.seed_count);
  for (std::size_t c = 0; c < r.cells.size(); ++c) {
    CellReport rep;
    rep.cell = &r.cells[c];
    std::vector<double> xt, pos, hdg, drift;
    for (std::size_t i = c * n; i < (c + 1) * n && i < r.runs.size(); ++i) {
      const SweepRun& s = r.runs[i];
      ++rep.runs;
      if (!s.reached) ++rep.not_reached;
      xt.push_back(100.0 * s.max_cross_track_error_m);
      pos.push_back(100.0 * s.final_position_error_m);
      hdg.push_back(s.final_heading_error_deg);
      drift.push_back(100.0 * s.odometry_drift_m);
    }
    rep.cross_track_cm = summarise(xt);
    rep.position_cm = summarise(pos);
    rep.heading_deg = summarise(hdg);
    rep.drift_cm = summarise(drift);
    out.push_back(rep);
  }
  return out;
}

int notReached(const std::vector<CellReport>& cells) {
  int n = 0;
  for (const CellReport& c : cells) n += c.not_reached;
  return n;
}

}  // namespace

void printSweepTable(std::ostream& o, const SweepResults& r) {
  const std::vector<CellReport> cells = cellReports(r);
  char line[512];
  std::snprintf(line, sizeof line,
                "sweep %s: %zu runs, %zu cells x %d seeds (%d..%d), %d not reached\n",
                r.fingerprint.c_str(), r.runs.size(), r.cells.size(), r.seed_count, r.first_seed,
                r.first_seed + r.seed_count - 1, notReached(cells));
  o << line;
  o << "each metric: mean / p95 / worst over the cell's seeds\n";
  std::snprintf(line, sizeof line, "%-22s %-10s %-12s %-12s %4s %-22s %-22s %-22s %s\n", "route",
                "robot", "control", "noise", "miss", "max cross-track [cm]", "final position [cm]",
                "final heading [deg]", "odometry drift [cm]");
  o << line;
  for (const CellReport& c : cells) {
    std::snprintf(line, sizeof line, "%-22s %-10s %-12s %-12s %4d", c.cell->route.c_str(),
                  c.cell->robot.c_str(), c.cell->control.c_str(), c.cell->noise.c_str(),
                  c.not_reached);
    o << line;
    for (int m = 0; m < 4; ++m) {
      const Summary& s = metric(c, m);
      std::snprintf(line, sizeof line, " %6.2f /%6.2f /%6.2f", s.mean, s.p95, s.worst);
      o << line;
    }
    o << "\n";
  }
}

void printSweepJson(std::ostream& o, const SweepResults& r) {
  const std::vector<CellReport> cells = cellReports(r);
  o << "{\n  \"fingerprint\": " << jsonString(r.fingerprint) << ",\n  \"runs\": " << r.runs.size()
    << ",\n  \"seeds\": {\"first\": " << r.first_seed << ", \"count\": " << r.seed_count
    << "},\n  \"not_reached\": " << notReached(cells) << ",\n  \"cells\": [\n";
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const CellReport& c = cells[i];
    o << "    {\n      \"route\": " << jsonString(c.cell->route)
      << ",\n      \"route_file\": " << jsonString(c.cell->route_file)
      << ",\n      \"robot\": " << jsonString(c.cell->robot)
      << ",\n      \"control\": " << jsonString(c.cell->control)
      << ",\n      \"noise\": " << jsonString(c.cell->noise) << ",\n      \"runs\": " << c.runs
      << ",\n      \"not_reached\": " << c.not_reached;
    for (int m = 0; m < 4; ++m) {
      const Summary& s = metric(c, m);
      o << ",\n      \"" << kMetricKeys[m] << "\": {\"mean\": " << jsonNumber(s.mean)
        << ", \"p95\": " << jsonNumber(s.p95) << ", \"worst\": " << jsonNumber(s.worst) << "}";
    }
    o << "\n    }" << (i + 1 < cells.size() ? "," : "") << "\n";
  }
  o << "  ]\n}\n";
}

namespace {

/// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string csvField(const std::string& v) {
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string q = "\"";
  for (const char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

void printSweepCsv(std::ostream& o, const SweepResults& r) {
  o << "route,route_file,robot,control,noise,runs,not_reached";
  for (const char* k : kMetricKeys) o << "," << k << "_mean," << k << "_p95," << k << "_worst";
  o << "\n";
  for (const CellReport& c : cellReports(r)) {
    o << csvField(c.cell->route) << "," << csvField(c.cell->route_file) << ","
      << csvField(c.cell->robot) << "," << csvField(c.cell->control) << ","
      << csvField(c.cell->noise) << "," << c.runs << "," << c.not_reached;
    for (int m = 0; m < 4; ++m) {
      const Summary& s = metric(c, m);
      o << "," << jsonNumber(s.mean) << "," << jsonNumber(s.p95) << "," << jsonNumber(s.worst);
    }
    o << "\n";
  }
}

void writeSweepReport(std::ostream& out, const SweepResults& r, bool json, config::OutputFile* csv) {
  if (json) {
    printSweepJson(out, r);
  } else {
    printSweepTable(out, r);
  }
  if (csv == nullptr) return;
  std::ostringstream text;
  printSweepCsv(text, r);
  csv->write(text.str());
  csv->commit();
  if (!json) out << "  wrote " << csv->path() << "\n";
}

std::string sweepRunLabel(const SweepResults& r, std::size_t index) {
  const auto n = static_cast<std::size_t>(r.seed_count);
  std::string label = "run " + std::to_string(index);
  if (index / n >= r.cells.size()) return label;
  const SweepCell& c = r.cells[index / n];
  return label + " (" + c.route + " " + c.robot + " " + c.control + " " + c.noise + ", seed " +
         std::to_string(r.first_seed + static_cast<int>(index % n)) + ")";
}

}  // namespace cli
}  // namespace omni
