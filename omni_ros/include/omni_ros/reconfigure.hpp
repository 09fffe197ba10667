/// @file reconfigure.hpp
/// @brief dynamic_reconfigure for omni_driver without the stock server.
///
/// Debian 12's generator works (DriverConfig.h is generated from
/// omni_ros/cfg/Driver.cfg at build time) and gives the description that
/// `dynparam` and the Python client read. The stock
/// dynamic_reconfigure::Server clamps an out-of-range value into its range
/// before the node sees it, so a mistyped 9 m/s would silently become 5;
/// the driver therefore serves the same interface itself (~set_parameters,
/// latched ~parameter_descriptions and ~parameter_updates) and refuses such
/// a request with the parameter's range. These functions are the pure part
/// (no node handle), unit-tested in test/ros/test_conversions.cpp.
#pragma once

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/ConfigDescription.h>

#include "omni_ros/driver_params.hpp"

namespace omni {
namespace ros_driver {

/// The description published on ~parameter_descriptions (types, ranges,
/// generated from Driver.cfg) with `current` as its defaults.
dynamic_reconfigure::ConfigDescription reconfigureDescription(const RuntimeParams& current);
/// The configuration message (~parameter_updates, the service's response).
dynamic_reconfigure::Config toConfigMessage(const RuntimeParams& p);
/// `current` with the request's values applied. Throws ParameterError for an
/// unknown name, a wrong type, a value outside its range (the message names
/// the range) or a non-finite value; nothing is applied then.
RuntimeParams applyReconfigure(const RuntimeParams& current,
                               const dynamic_reconfigure::Config& request);

}  // namespace ros_driver
}  // namespace omni
