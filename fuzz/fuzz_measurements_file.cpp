// libFuzzer target: the measurements file of `omni calibrate --measurements`
// (omni_calibration's parseMeasurements) for the default routine's legs. Any
// text either gives one offset per measurement, each finite and within
// +-500 mm and +-90 deg, or a config::ConfigError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "omni_calibration/calibration_routine.hpp"
#include "omni_calibration/measurements_file.hpp"
#include "omni_config/config_error.hpp"
#include "omni_core/angles.hpp"

using namespace omni;

namespace {

const std::vector<std::string>& routineLegs() {
  static const std::vector<std::string> names = [] {
    const host::RoutineConfig routine{};
    std::vector<std::string> n;
    for (const auto& l : host::calibrationLegs(routine)) n.push_back(l.name);
    for (const auto& l : host::validationLegs(routine)) n.push_back(l.name);
    return n;
  }();
  return names;
}

bool within(double v, double limit) { return std::isfinite(v) && std::fabs(v) <= limit; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const std::vector<host::MarkOffset> offsets =
        host::parseMeasurements(text, "measurements.yaml", routineLegs());
    fuzz::check(offsets.size() == routineLegs().size(), "one offset per measurement");
    for (const host::MarkOffset& o : offsets) {
      fuzz::check(within(o.dx_m, 0.5) && within(o.dy_m, 0.5), "offset within 500 mm");
      fuzz::check(within(o.dyaw_rad, degToRad(90.0)), "heading offset within 90 deg");
    }
  } catch (const config::ConfigError&) {
  } catch (const std::exception& e) {
    fuzz::unexpected(e.what());
  }
  return 0;
}
