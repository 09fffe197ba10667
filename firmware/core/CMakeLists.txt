# The firmware core built for the host (the simulator and the emulator run it
# on the simulated board, firmware/sim). The same sources build for the
# STM32 in firmware/CMakeLists.txt through sources.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
add_library(omni_fw_core STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src/config.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/firmware.cpp)
target_include_directories(omni_fw_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/omni_core/include>)
target_link_libraries(omni_fw_core PUBLIC omni_protocol)
set_target_properties(omni_fw_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The target's constraints on the host too: a use of exceptions or RTTI in the
# core fails this build, not only the ARM one.
target_compile_options(omni_fw_core PRIVATE -fno-exceptions -fno-rtti)
