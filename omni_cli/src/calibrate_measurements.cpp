#include "calibrate_measurements.hpp"

#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "omni_config/args.hpp"
#include "omni_config/yaml_file.hpp"
#include "omni_core/angles.hpp"

namespace omni {
namespace cli {
namespace {

std::string legName(const host::MeasurementRequest& r) {
  return r.leg != nullptr ? r.leg->name : "start";
}

/// Reads one number from the person at the terminal; asks again on a bad
/// answer; end of input aborts the routine (the robot is already still).
double askNumber(const std::string& question, double lo, double hi) {
  for (int attempt = 0; attempt < 5; ++attempt) {
    std::cerr << "  " << question << ": " << std::flush;
    std::string line;
    if (!std::getline(std::cin, line)) {
      throw std::runtime_error("end of input while waiting for a measurement");
    }
    try {
      const double v = Args::number(question, line.empty() ? std::string("x") : line);
      if (v >= lo && v <= hi) return v;
      std::cerr << "  (expected a number in [" << lo << ", " << hi << "])\n";
    } catch (const UsageError&) {
      std::cerr << "  (expected a number, e.g. 2.5 or -1)\n";
    }
  }
  throw std::runtime_error("no valid answer to '" + question + "' after 5 tries");
}

}  // namespace

Pose2 applyOffset(const Pose2& target, const Offset& o) {
  return Pose2{target.x_m + o.dx_m, target.y_m + o.dy_m, wrapToPi(target.yaw_rad + o.dyaw_rad)};
}

std::vector<Offset> loadMeasurements(const std::string& path,
                                     const std::vector<std::string>& legs) {
  try {
    return host::loadMeasurements(path, legs);
  } catch (const config::ConfigError& e) {
    throw UsageError(e.what());
  }
}

Offset askOffset(const host::MeasurementRequest& r) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3);
  s << "\nMeasurement " << r.index << " of " << r.count << ", after '" << legName(r)
    << "'. The robot is stopped; its floor mark is at x " << r.target.x_m << " m, y "
    << r.target.y_m << " m, heading " << std::setprecision(1) << radToDeg(r.target.yaw_rad)
    << " deg from the start mark (x = forward at the start, y = left, heading\n"
    << "counter-clockwise seen from above). Measure the robot's centre mark from the floor mark:\n";
  std::cerr << s.str();
  Offset o;
  o.dx_m = askNumber("offset along x [mm, + = forward of the mark]", -500, 500) * 1e-3;
  o.dy_m = askNumber("offset along y [mm, + = left of the mark]", -500, 500) * 1e-3;
  o.dyaw_rad = degToRad(askNumber("heading offset [deg, + = turned counter-clockwise]", -90, 90));
  return o;
}

}  // namespace cli
}  // namespace omni
