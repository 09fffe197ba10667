# omni_host: the host side shared by the `omni` command and the ROS driver
# (config loading, backend selection, estimators, twist -> wheel set points).
# No ROS.
find_package(yaml-cpp REQUIRED)

add_library(omni_host STATIC
  src/host_config.cpp
  src/base_controller.cpp
  src/backend.cpp)
target_include_directories(omni_host PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(omni_host PUBLIC omni_core omni_io omni_config omni_sim omni_serial)
target_compile_definitions(omni_host PRIVATE
  OMNI_ROBOT_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  OMNI_ROBOT_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/config")
set_target_properties(omni_host PROPERTIES POSITION_INDEPENDENT_CODE ON)
