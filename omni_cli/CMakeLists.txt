# omni_cli: the `omni` command (no ROS).
add_library(omni_cli_lib STATIC
  src/route.cpp
  src/metrics.cpp
  src/runner.cpp
  src/report.cpp
  src/output_file.cpp)
target_include_directories(omni_cli_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(omni_cli_lib PUBLIC omni_host)
if(TARGET omni_sim)
  target_link_libraries(omni_cli_lib PUBLIC omni_sim)  # runner.hpp: sim_config.hpp
endif()

add_executable(omni src/main.cpp src/commands.cpp src/probe.cpp src/calibrate.cpp)
target_link_libraries(omni PRIVATE omni_cli_lib)
if(TARGET omni_serial)
  target_link_libraries(omni PRIVATE omni_serial)
endif()
install(TARGETS omni RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
