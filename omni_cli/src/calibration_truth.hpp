// A simulated plant's true values in the terms of a calibration file, for
// `omni calibrate` (estimate beside truth) and `omni mcu-emulator
// --calibration` (a file checked against the emulated robot).
#pragma once

#include <string>
#include <vector>

#include "omni_calibration/calibration.hpp"
#include "omni_host/backend.hpp"
#include "omni_host/host_config.hpp"

namespace omni {
namespace cli {

/// What a perfect `omni calibrate` would write for the plant (sigmas zero).
host::Calibration calibrationFromTruth(const host::SimSensorTruth& truth,
                                       const host::HostConfig& nominal);

/// One estimated parameter beside the plant's true value.
struct TruthRow {
  std::string name;
  std::string unit;
  double estimate = 0.0;
  double sigma = 0.0;
  double truth = 0.0;
};

/// The rows of every parameter `c` estimates, with their values in `truth`.
std::vector<TruthRow> truthRows(const host::Calibration& c, const host::Calibration& truth);

}  // namespace cli
}  // namespace omni
