/// @file measurements_file.hpp
/// @brief The measurements file of `omni calibrate --measurements FILE`:
///        the robot's offset from each floor mark, measured with a tape
///        after each leg of the routine (docs/calibration.md). No ROS.
#pragma once

#include <string>
#include <vector>

namespace omni {
namespace host {

/// The robot's centre mark measured from one floor mark, start frame.
struct MarkOffset {
  double dx_m = 0.0;      ///< along x [m], + = forward of the mark
  double dy_m = 0.0;      ///< along y [m], + = left of the mark
  double dyaw_rad = 0.0;  ///< heading [rad], + = turned counter-clockwise
};

/// Reads a measurements file: `points:` a list of {leg, dx_mm, dy_mm,
/// dyaw_deg}, exactly one per measurement, in the routine's order (`legs`
/// names them; a point's optional `leg` must match). Offsets within
/// +-500 mm and +-90 deg. Throws config::ConfigError "FILE:LINE:COL: key
/// ...: ..." for a missing file, a missing, unknown or duplicate key, a
/// value out of range and a leg of another routine.
std::vector<MarkOffset> loadMeasurements(const std::string& path,
                                         const std::vector<std::string>& legs);
/// The same for the file's text (`name` stands for the file in messages).
std::vector<MarkOffset> parseMeasurements(const std::string& text, const std::string& name,
                                          const std::vector<std::string>& legs);

}  // namespace host
}  // namespace omni
