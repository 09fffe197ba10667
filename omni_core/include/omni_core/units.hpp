/// @file units.hpp
/// @brief Unit conversions used at the edges (config files, reports, the CLI).
#pragma once

#include "omni_core/angles.hpp"

namespace omni {

/// Revolutions per minute to radians per second.
constexpr double rpmToRadPerSec(double speed_rpm) { return speed_rpm * (kTwoPi / 60.0); }
/// Radians per second to revolutions per minute.
constexpr double radPerSecToRpm(double speed_rad_s) { return speed_rad_s * (60.0 / kTwoPi); }
/// Centimetres to metres.
constexpr double cmToM(double length_cm) { return length_cm * 0.01; }
/// Metres to centimetres.
constexpr double mToCm(double length_m) { return length_m * 100.0; }

}  // namespace omni
