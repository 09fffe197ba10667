/// @file protocol.hpp
/// @brief The protocol now lives in its own library without dependencies
///        (omni_protocol/protocol.hpp, namespace omni::protocol), shared with
///        the firmware. This header keeps the host code's names
///        (omni::serial::Frame, ...) working while it moves over.
#pragma once

#include "omni_protocol/protocol.hpp"

namespace omni {
namespace serial {
using namespace omni::protocol;  // NOLINT(google-build-using-namespace): transitional alias
}  // namespace serial
}  // namespace omni
