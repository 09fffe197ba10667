# The protocol library's sources and headers, for any CMake build (the host
# target in CMakeLists.txt here, the arm-none-eabi firmware build through
# firmware/core/sources.cmake). No dependencies.
get_filename_component(_omni_protocol_root "${CMAKE_CURRENT_LIST_DIR}" ABSOLUTE)
set(OMNI_PROTOCOL_SOURCES
  ${_omni_protocol_root}/src/protocol.cpp
  ${_omni_protocol_root}/src/parser.cpp)
set(OMNI_PROTOCOL_INCLUDE_DIRS ${_omni_protocol_root}/include)
unset(_omni_protocol_root)
