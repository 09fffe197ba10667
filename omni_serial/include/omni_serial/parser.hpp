/// @file parser.hpp
/// @brief See omni_protocol/parser.hpp (the frame parser moved with the
///        protocol); the host code's names keep working through omni::serial.
#pragma once

#include "omni_protocol/parser.hpp"
#include "omni_serial/protocol.hpp"
