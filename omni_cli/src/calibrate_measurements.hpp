// Where `omni calibrate` learns the robot's real pose after each leg when
// it is not the simulator's ground truth: a --measurements file, or a person
// at the terminal with a tape measure (offsets from each floor mark).
#pragma once

#include <string>
#include <vector>

#include "omni_calibration/calibration_routine.hpp"
#include "omni_calibration/measurements_file.hpp"
#include "omni_core/se2.hpp"

namespace omni {
namespace cli {

/// Offsets of one measurement from its floor mark, start frame.
using Offset = host::MarkOffset;

/// The floor mark `target` moved by `offset`.
Pose2 applyOffset(const Pose2& target, const Offset& offset);

/// --measurements FILE (omni_calibration's loadMeasurements, whose
/// config::ConfigError becomes a UsageError naming the file, line and key).
std::vector<Offset> loadMeasurements(const std::string& path, const std::vector<std::string>& legs);

/// Asks the person at the terminal for the offsets after request `r`
/// (standard error and input); std::runtime_error at the end of input.
Offset askOffset(const host::MeasurementRequest& r);

}  // namespace cli
}  // namespace omni
