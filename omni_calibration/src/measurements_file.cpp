/// @file measurements_file.cpp
/// @brief The measurements file (omni_calibration/measurements_file.hpp),
///        read through omni_config's one reader.
#include "omni_calibration/measurements_file.hpp"

#include "omni_config/yaml_file.hpp"
#include "omni_core/angles.hpp"

namespace omni {
namespace host {
namespace {

using config::Section;

std::vector<MarkOffset> read(Section& root, const std::vector<std::string>& legs) {
  root.allowOnly({"points"});
  std::vector<Section> list = root.list("points", legs.size(), legs.size());
  std::vector<MarkOffset> out;
  const config::Range offset_mm = config::closed(-500.0, 500.0);
  const config::Range offset_deg = config::closed(-90.0, 90.0);
  for (std::size_t i = 0; i < list.size(); ++i) {
    Section& p = list[i];
    p.allowOnly({"leg", "dx_mm", "dy_mm", "dyaw_deg"});
    if (p.has("leg")) {  // a file for another routine is refused by name
      const std::string leg = p.text("leg");
      if (leg != legs[i])
        p.fail("leg", "'" + leg + "': measurement " + std::to_string(i + 1) +
                          " of this routine is after '" + legs[i] + "'");
    }
    MarkOffset o;
    o.dx_m = p.number("dx_mm", offset_mm) * 1e-3;
    o.dy_m = p.number("dy_mm", offset_mm) * 1e-3;
    o.dyaw_rad = degToRad(p.number("dyaw_deg", offset_deg));
    p.finish();
    out.push_back(o);
  }
  root.finish();
  return out;
}

}  // namespace

std::vector<MarkOffset> loadMeasurements(const std::string& path,
                                         const std::vector<std::string>& legs) {
  Section root = Section::load(path);
  return read(root, legs);
}

std::vector<MarkOffset> parseMeasurements(const std::string& text, const std::string& name,
                                          const std::vector<std::string>& legs) {
  Section root = Section::parse(text, name);
  return read(root, legs);
}

}  // namespace host
}  // namespace omni
