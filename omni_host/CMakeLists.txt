# omni_host: the host side shared by the `omni` command and the ROS driver
# (config loading, backend selection, estimators, the drive loop). No ROS.
# The calibration above it is omni_calibration.
# The backends are optional: each one left out of the build
# (OMNI_BUILD_OMNI_SIM / OMNI_BUILD_OMNI_SERIAL = OFF) is refused by name at
# run time. They are linked PRIVATE: omni_host's headers show neither (a
# target that includes omni_sim or omni_serial headers links them itself).
find_package(yaml-cpp REQUIRED)

add_library(omni_host STATIC
  src/host_config.cpp
  src/base_controller.cpp
  src/backend.cpp
  src/paced_robot_io.cpp
  src/drive_supervisor.cpp
  src/mcu_faults.cpp
  src/stall_detector.cpp
  src/stop_signals.cpp)
target_include_directories(omni_host PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(omni_host PUBLIC omni_core omni_io omni_config)
# omni_protocol/faults.hpp (the fault word's table; header-only use).
target_link_libraries(omni_host PRIVATE omni_protocol)
if(TARGET omni_sim)
  target_link_libraries(omni_host PRIVATE omni_sim)
  target_compile_definitions(omni_host PRIVATE OMNI_HOST_HAVE_SIM=1)
endif()
if(TARGET omni_serial)
  target_link_libraries(omni_host PRIVATE omni_serial)
  target_compile_definitions(omni_host PRIVATE OMNI_HOST_HAVE_SERIAL=1)
endif()
set_target_properties(omni_host PROPERTIES POSITION_INDEPENDENT_CODE ON)
