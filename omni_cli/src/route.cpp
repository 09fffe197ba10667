#include "omni_cli/route.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "omni_core/angles.hpp"

namespace omni {
namespace cli {

namespace {

constexpr int kMaxWaypoints = 64;  // WaypointFollower<64>

std::string at(const std::string& file, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return file + ":1:1";
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& what) {
  throw RouteError(at(file, n) + ": " + what);
}

void onlyKeys(const std::string& file, const YAML::Node& map, const std::string& where,
              std::initializer_list<const char*> allowed) {
  if (!map.IsMap()) fail(file, map, where + ": expected a map");
  for (const auto& kv : map) {
    const std::string k = kv.first.Scalar();
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; })) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      fail(file, kv.first, "unknown key '" + k + "' in " + where + " (expected one of: " + list + ")");
    }
  }
}

double number(const std::string& file, const YAML::Node& map, const char* key, const std::string& where) {
  const YAML::Node n = map[key];
  if (!n.IsDefined() || n.IsNull()) fail(file, map, where + ": missing '" + key + "' (a number)");
  if (!n.IsScalar()) fail(file, n, where + "." + key + ": expected a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(file, n, where + "." + key + ": expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(file, n, where + "." + key + ": expected a finite number, got '" + n.Scalar() + "'");
  return v;
}

std::optional<double> optionalNumber(const std::string& file, const YAML::Node& map, const char* key,
                                     const std::string& where) {
  const YAML::Node n = map[key];
  if (!n.IsDefined()) return std::nullopt;
  return number(file, map, key, where);
}

}  // namespace

Route loadRoute(const std::string& path) {
  Route r;
  r.file = path;
  r.name = std::filesystem::path(path).stem().string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw RouteError(path + ":1:1: cannot open the file");
  } catch (const YAML::ParserException& e) {
    throw RouteError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) fail(path, root, "expected a map with a 'waypoints' list");
  onlyKeys(path, root, "the file",
           {"name", "units", "mode", "start", "tolerance", "max_speed", "waypoints"});

  if (root["name"]) {
    if (!root["name"].IsScalar()) fail(path, root["name"], "name: expected a string");
    r.name = root["name"].Scalar();
  }
  double scale = 0.01;
  if (root["units"]) {
    r.units = root["units"].Scalar();
    if (r.units == "cm") {
      scale = 0.01;
    } else if (r.units == "m") {
      scale = 1.0;
    } else {
      fail(path, root["units"], "units: expected cm or m, got '" + r.units + "'");
    }
  }
  if (root["mode"]) {
    r.mode_name = root["mode"].Scalar();
    if (r.mode_name == "trajectory") {
      r.mode = MotionMode::kTrajectory;
    } else if (r.mode_name == "centered_turn") {
      r.mode = MotionMode::kCenteredTurn;
    } else if (r.mode_name == "drive_forward") {
      r.mode = MotionMode::kDriveForward;
    } else {
      fail(path, root["mode"],
           "mode: expected trajectory, centered_turn or drive_forward, got '" + r.mode_name + "'");
    }
  }
  if (const YAML::Node s = root["start"]) {
    onlyKeys(path, s, "start", {"x", "y", "heading"});
    r.start.x_m = number(path, s, "x", "start") * scale;
    r.start.y_m = number(path, s, "y", "start") * scale;
    r.start.yaw_rad = wrapToPi(degToRad(optionalNumber(path, s, "heading", "start").value_or(0.0)));
  }
  if (const YAML::Node t = root["tolerance"]) {
    onlyKeys(path, t, "tolerance", {"position", "heading"});
    if (auto p = optionalNumber(path, t, "position", "tolerance")) {
      if (!(*p > 0.0)) fail(path, t["position"], "tolerance.position: expected a number > 0");
      r.position_tolerance_m = *p * scale;
    }
    if (auto h = optionalNumber(path, t, "heading", "tolerance")) {
      if (!(*h > 0.0)) fail(path, t["heading"], "tolerance.heading: expected a number > 0 (degrees)");
      r.heading_tolerance_rad = degToRad(*h);
    }
  }
  if (root["max_speed"]) {
    const double v = number(path, root, "max_speed", "the file");
    if (!(v > 0.0)) fail(path, root["max_speed"], "max_speed: expected a number > 0 (" + r.units + "/s)");
    r.max_speed_m_s = v * scale;
  }
  const YAML::Node list = root["waypoints"];
  if (!list.IsDefined() || list.IsNull()) fail(path, root, "missing 'waypoints' (a list of {x, y[, heading]})");
  if (!list.IsSequence()) fail(path, list, "waypoints: expected a list of {x, y[, heading]}");
  if (list.size() == 0) fail(path, list, "waypoints: the list is empty; expected at least one waypoint");
  if (list.size() > static_cast<std::size_t>(kMaxWaypoints)) {
    fail(path, list, "waypoints: " + std::to_string(list.size()) + " waypoints; at most " +
                         std::to_string(kMaxWaypoints) + " are supported");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node w = list[i];
    const std::string where = "waypoints[" + std::to_string(i) + "]";
    onlyKeys(path, w, where, {"x", "y", "heading"});
    Waypoint wp;
    wp.x_m = number(path, w, "x", where) * scale;
    wp.y_m = number(path, w, "y", where) * scale;
    if (auto h = optionalNumber(path, w, "heading", where)) {
      wp.has_yaw = true;
      wp.yaw_rad = wrapToPi(degToRad(*h));
    }
    r.waypoints.push_back(wp);
    r.waypoint_marks.push_back({w.Mark().line + 1, w.Mark().column + 1});
  }
  return r;
}

std::vector<Pose2> referencePolyline(const Route& route) {
  std::vector<Pose2> pts{route.start};
  Pose2 at = route.start;
  for (const Waypoint& w : route.waypoints) {
    if (route.mode == MotionMode::kDriveForward) pts.push_back(Pose2{w.x_m, at.y_m, at.yaw_rad});
    double held = at.yaw_rad;
    if (route.mode == MotionMode::kCenteredTurn && std::hypot(w.x_m - at.x_m, w.y_m - at.y_m) > 0.0) {
      held = std::atan2(w.y_m - at.y_m, w.x_m - at.x_m);  // it turns to face the waypoint
    }
    at = Pose2{w.x_m, w.y_m, w.has_yaw ? w.yaw_rad : held};
    pts.push_back(at);
  }
  return pts;
}

Placement placeRoute(const Route& route, double half_x_m, double half_y_m, double footprint_radius_m) {
  const std::vector<Pose2> pts = referencePolyline(route);
  double min_x = pts[0].x_m, max_x = pts[0].x_m, min_y = pts[0].y_m, max_y = pts[0].y_m;
  for (const Pose2& p : pts) {
    min_x = std::min(min_x, p.x_m);
    max_x = std::max(max_x, p.x_m);
    min_y = std::min(min_y, p.y_m);
    max_y = std::max(max_y, p.y_m);
  }
  Placement pl;
  pl.offset_x_m = -0.5 * (min_x + max_x);
  pl.offset_y_m = -0.5 * (min_y + max_y);
  const double room_x = half_x_m - footprint_radius_m;
  const double room_y = half_y_m - footprint_radius_m;
  for (std::size_t i = 0; i < route.waypoints.size(); ++i) {
    const Waypoint& w = route.waypoints[i];
    const double wx = w.x_m + pl.offset_x_m;
    const double wy = w.y_m + pl.offset_y_m;
    if (std::abs(wx) > room_x + 1e-9 || std::abs(wy) > room_y + 1e-9) {
      std::ostringstream s;
      s.precision(4);
      s << route.file << ":" << route.waypoint_marks[i].line << ":" << route.waypoint_marks[i].column
        << ": waypoints[" << i << "] lies outside the arena: the route spans " << (max_x - min_x)
        << " x " << (max_y - min_y) << " m, and the robot (footprint radius " << footprint_radius_m
        << " m) fits a route of at most " << 2.0 * room_x << " x " << 2.0 * room_y << " m";
      throw RouteError(s.str());
    }
  }
  return pl;
}

}  // namespace cli
}  // namespace omni
