# The portable firmware core, for any build (host CMake in this repository,
# the arm-none-eabi build in firmware/CMakeLists.txt):
#   include(<repo>/firmware/core/sources.cmake)
#   add_library(x ${OMNI_FW_CORE_SOURCES})
#   target_include_directories(x PUBLIC ${OMNI_FW_CORE_INCLUDE_DIRS})
# Needs nothing but a C++17 compiler and its freestanding-friendly headers
# (<array>, <cmath>, <cstdint>, <cstring>, <algorithm>, <limits>): no heap,
# no exceptions, no RTTI, no iostream. OMNI_FW_DOUBLE selects double loops.
get_filename_component(_omni_fw_root "${CMAKE_CURRENT_LIST_DIR}/../.." ABSOLUTE)
# The core's own files, and the protocol library's (a host build has it as
# its own target); OMNI_FW_CORE_SOURCES is both, for a build from scratch.
set(OMNI_FW_CORE_OWN_SOURCES
  ${_omni_fw_root}/firmware/core/src/config.cpp
  ${_omni_fw_root}/firmware/core/src/firmware.cpp
  ${_omni_fw_root}/firmware/core/src/runaway_detector.cpp)
include(${_omni_fw_root}/omni_protocol/sources.cmake)
set(OMNI_FW_CORE_SOURCES ${OMNI_FW_CORE_OWN_SOURCES} ${OMNI_PROTOCOL_SOURCES})
set(OMNI_FW_CORE_INCLUDE_DIRS
  ${_omni_fw_root}/firmware/core/include
  ${OMNI_PROTOCOL_INCLUDE_DIRS}
  ${_omni_fw_root}/omni_core/include)
unset(_omni_fw_root)
