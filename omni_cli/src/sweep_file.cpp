#include "sweep_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "omni_calibration/calibration.hpp"
#include "omni_config/config_dir.hpp"
#include "omni_config/yaml_file.hpp"

namespace omni {
namespace cli {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;
using config::Section;

std::string readText(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// FNV-1a, 64 bits: a fingerprint, not a security measure.
void fnv1a(std::uint64_t& h, const std::string& text) {
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  h ^= 0xffU;  // a separator, so that "ab"+"c" differs from "a"+"bc"
  h *= 1099511628211ULL;
}

/// `p` relative to the sweep file's directory (absolute paths stay).
std::string besideSweep(const std::string& sweep_file, const std::string& p) {
  const fs::path path(p);
  if (path.is_absolute()) return p;
  return (fs::path(sweep_file).parent_path() / path).lexically_normal().string();
}

/// `k`'s path (or the n-th of its list), resolved, and readable: else a
/// ConfigError at the key, before anything runs.
std::string namedFile(const Section& s, const std::string& k, const std::string& p,
                      const std::string& sweep_file) {
  std::string f = besideSweep(sweep_file, p);
  std::error_code ec;
  if (!fs::is_regular_file(f, ec) || !std::ifstream(f)) s.fail(k, "cannot read the file " + f);
  return f;
}

/// The same rule as the simulator's noise option: a path has a '/' or ends in .yaml.
bool isNoiseFile(const std::string& p) {
  return p.find('/') != std::string::npos ||
         (p.size() > 5 && p.compare(p.size() - 5, 5, ".yaml") == 0);
}

/// Names label the report's rows and CSV cells: letters, digits, '_', '-', '.'.
std::string nameOf(Section& s, std::set<std::string>& seen, const std::string& list) {
  std::string n = s.text("name");
  bool ok = !n.empty() && n.size() <= 64;
  for (const char c : n)
    ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
  if (!ok) s.fail("name", "'" + n + "': expected 1 to 64 letters, digits, '_', '-' or '.'");
  if (!seen.insert(n).second) s.fail("name", "'" + n + "' is given twice in " + list);
  return n;
}

std::vector<SweepRobot> readRobots(Section& root, const std::string& file) {
  if (!root.has("robots")) return {SweepRobot{"default", "", ""}};
  std::vector<SweepRobot> out;
  std::set<std::string> seen;
  for (Section& r : root.list("robots", 1, kMaxSweepEntries)) {
    r.allowOnly({"name", "plant", "calibration"});
    SweepRobot robot;
    robot.name = nameOf(r, seen, "robots");
    robot.plant = namedFile(r, "plant", r.text("plant"), file);
    if (r.has("calibration"))
      robot.calibration = namedFile(r, "calibration", r.text("calibration"), file);
    r.finish();
    out.push_back(robot);
  }
  return out;
}

std::vector<ControlOverride> readOverrides(Section& c) {
  std::vector<ControlOverride> out;
  if (!c.has("set")) return out;
  Section set = c.section("set");
  for (const std::string& k : set.keys()) {
    ControlOverride o;
    o.key = k;
    o.at = config::where(set.file(), set.markOf(k));
    o.value = set.text(k);
    o.sweep_key = set.key(k);
    out.push_back(o);
  }
  return out;
}

std::vector<SweepControl> readControls(Section& root) {
  if (!root.has("controls")) return {SweepControl{"default", {}}};
  std::vector<SweepControl> out;
  std::set<std::string> seen;
  for (Section& c : root.list("controls", 1, kMaxSweepEntries)) {
    c.allowOnly({"name", "set"});
    SweepControl control;
    control.name = nameOf(c, seen, "controls");
    control.set = readOverrides(c);
    c.finish();
    out.push_back(control);
  }
  return out;
}

void readSeeds(Section& root, SweepGrid& g) {
  if (!root.has("seeds")) return;
  Section s = root.section("seeds");
  s.allowOnly({"first", "count"});
  g.first_seed = s.integer("first", 0, 1000000000);
  g.seed_count = s.integer("count", 1, kMaxSweepSeeds);
  s.finish();
}

std::string fingerprintOf(const SweepGrid& g) {
  std::uint64_t h = 14695981039346656037ULL;
  fnv1a(h, readText(g.file));
  fnv1a(h, readText(g.robot_yaml));
  fnv1a(h, readText(g.control_yaml));
  for (const std::string& r : g.routes) fnv1a(h, readText(r));
  for (const SweepRobot& r : g.robots) {
    fnv1a(h, r.plant.empty() ? std::string() : readText(r.plant));
    fnv1a(h, r.calibration.empty() ? std::string() : readText(r.calibration));
  }
  for (const std::string& n : g.noise) fnv1a(h, isNoiseFile(n) ? readText(n) : n);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

SweepGrid readSweepFile(const std::string& file) {
  SweepGrid g;
  g.file = file;
  Section root = Section::load(file);
  root.allowOnly({"config", "control", "routes", "robots", "controls", "noise", "seeds"});
  const fs::path config_dir(config::defaultConfigDir());
  g.robot_yaml = root.has("config") ? namedFile(root, "config", root.text("config"), file)
                                    : (config_dir / "robot.yaml").string();
  g.control_yaml = root.has("control") ? namedFile(root, "control", root.text("control"), file)
                                       : (config_dir / "control.yaml").string();
  g.route_labels = root.texts("routes", 1, kMaxSweepEntries);
  for (const std::string& r : g.route_labels)
    g.routes.push_back(namedFile(root, "routes", r, file));
  g.robots = readRobots(root, file);
  g.controls = readControls(root);
  g.noise_labels = root.has("noise") ? root.texts("noise", 1, kMaxSweepEntries)
                                     : std::vector<std::string>{"realistic"};
  for (const std::string& n : g.noise_labels)
    g.noise.push_back(isNoiseFile(n) ? namedFile(root, "noise", n, file) : n);
  readSeeds(root, g);
  root.finish();
  if (g.runCount() > kMaxSweepRuns) {
    throw ConfigError(config::where(file, root.mark()) + ": the grid has " +
                      std::to_string(g.runCount()) + " runs (cells x seeds); allowed at most " +
                      std::to_string(kMaxSweepRuns));
  }
  g.fingerprint = fingerprintOf(g);
  return g;
}

CellIndex cellIndex(const SweepGrid& g, std::size_t cell) {
  CellIndex c;
  c.noise = cell % g.noise.size();
  cell /= g.noise.size();
  c.control = cell % g.controls.size();
  cell /= g.controls.size();
  c.robot = cell % g.robots.size();
  c.route = cell / g.robots.size();
  return c;
}

namespace {

/// The base control file's YAML with `set` applied; each key path must be a
/// value the base file has (a misspelt key is an error, not a new key).
std::string overriddenControl(const SweepGrid& g, const std::vector<ControlOverride>& set) {
  YAML::Node root = YAML::Load(readText(g.control_yaml));
  for (const ControlOverride& o : set) {
    YAML::Node n = root;
    std::stringstream path(o.key);
    for (std::string part; std::getline(path, part, '.');) {
      const YAML::Node& map = n;  // const operator[]: never inserts
      if (!n.IsMap() || !map[part]) {
        throw ConfigError(o.at + ": key '" + o.sweep_key + "': no key '" + o.key + "' in " +
                          g.control_yaml + " (an override replaces a value the file has)");
      }
      n.reset(map[part]);
    }
    if (!n.IsScalar())
      throw ConfigError(o.at + ": key '" + o.sweep_key + "': '" + o.key + "' is not a value");
    n = o.value;
  }
  YAML::Emitter e;
  e << root;
  return e.c_str();
}

/// A control reader's error about an overridden key, told at the override:
/// "SWEEP:L:C: key 'controls[i].set.K' = V: allowed R (over CONTROL)".
[[noreturn]] void rethrowAtOverride(const ConfigError& e, const SweepGrid& g,
                                    const SweepControl& c) {
  const std::string what = e.what();
  for (const ControlOverride& o : c.set) {
    const std::string needle = ": key '" + o.key + "'";
    const std::size_t at = what.find(needle);
    if (at == std::string::npos) continue;
    throw ConfigError(o.at + ": key '" + o.sweep_key + "'" + what.substr(at + needle.size()) +
                      " (control '" + c.name + "' over " + g.control_yaml + ")");
  }
  throw ConfigError("control '" + c.name + "' over " + g.control_yaml + ": " + what);
}

}  // namespace

host::HostConfig sweepHostConfig(const SweepGrid& g, std::size_t robot, std::size_t control) {
  const SweepControl& c = g.controls[control];
  host::HostConfig h;
  if (c.set.empty()) {
    h = host::loadHostConfig(g.robot_yaml, g.control_yaml);
  } else {
    host::loadHostConfig(g.robot_yaml, g.control_yaml);  // the base file's own errors first
    const std::string control_text = overriddenControl(g, c.set);
    try {
      h = host::parseHostConfig(readText(g.robot_yaml), g.robot_yaml, control_text, g.control_yaml);
    } catch (const ConfigError& e) {
      rethrowAtOverride(e, g, c);
    }
  }
  host::applyCalibrationFile(g.robots[robot].calibration, h);
  return h;
}

}  // namespace cli
}  // namespace omni
