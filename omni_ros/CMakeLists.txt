# omni_ros: the ROS 1 driver (omni_driver). The only part of the project that
# links roscpp; it is a thin edge over omni_host (no math here).
find_package(catkin REQUIRED COMPONENTS
  roscpp rosgraph_msgs geometry_msgs nav_msgs sensor_msgs std_srvs
  visualization_msgs diagnostic_msgs diagnostic_updater tf2_ros dynamic_reconfigure)

# dynamic_reconfigure: Debian's generator (the .cfg runs itself) writes
# DriverConfig.h into the build tree. Not catkin's
# generate_dynamic_reconfigure_options(), which must precede catkin_package()
# at the top level; the header is all the driver needs (it serves the
# interface itself: include/omni_ros/reconfigure.hpp says why).
set(OMNI_DR_OUT ${CMAKE_CURRENT_BINARY_DIR}/dynamic_reconfigure)
add_custom_command(
  OUTPUT ${OMNI_DR_OUT}/include/omni_robot/DriverConfig.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${OMNI_DR_OUT}/include/omni_robot ${OMNI_DR_OUT}/share ${OMNI_DR_OUT}/python
  COMMAND ${CMAKE_COMMAND} -E env PYTHONNOUSERSITE=1 ${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cfg/Driver.cfg
          ${dynamic_reconfigure_BASE_DIR} ${OMNI_DR_OUT}/share ${OMNI_DR_OUT}/include/omni_robot ${OMNI_DR_OUT}/python
  DEPENDS cfg/Driver.cfg ${dynamic_reconfigure_BASE_DIR}/templates/ConfigType.h.template
  COMMENT "dynamic_reconfigure: generating DriverConfig.h from omni_ros/cfg/Driver.cfg")
add_custom_target(omni_driver_config_h DEPENDS ${OMNI_DR_OUT}/include/omni_robot/DriverConfig.h)

# Conversions and parameter checks: a small library of their own so that the
# gtest in test/ros can test them without a master.
add_library(omni_ros_edge STATIC
  src/conversions.cpp
  src/driver_params.cpp
  src/reconfigure.cpp)
target_include_directories(omni_ros_edge PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Generated headers (DriverConfig.h; SetPose.h from the top level's
# generate_messages) as SYSTEM: their code is not ours to warn about.
target_include_directories(omni_ros_edge SYSTEM PUBLIC ${catkin_INCLUDE_DIRS}
  ${OMNI_DR_OUT}/include ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
add_dependencies(omni_ros_edge omni_driver_config_h ${PROJECT_NAME}_generate_messages_cpp)
target_link_libraries(omni_ros_edge PUBLIC omni_host omni_calibration ${catkin_LIBRARIES})

# The driver: wiring and the loop, commands, publishing, diagnostics. A
# library, so that a test can run several drivers in one process.
add_library(omni_ros_driver STATIC
  src/omni_driver.cpp
  src/driver_commands.cpp
  src/driver_publisher.cpp
  src/driver_diagnostics.cpp)
target_link_libraries(omni_ros_driver PUBLIC omni_ros_edge)
# omni_protocol/faults.hpp: the fault names in the diagnostics.
target_link_libraries(omni_ros_driver PRIVATE omni_protocol)

add_executable(omni_driver src/omni_driver_node.cpp)
target_link_libraries(omni_driver PRIVATE omni_ros_driver)

# Benchmark node: odom/tf rates and cmd_vel -> wheel set point latency
# (omni_ros/scripts/bench_driver.sh runs it next to the driver).
add_executable(omni_driver_bench bench/driver_bench.cpp)
target_include_directories(omni_driver_bench SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(omni_driver_bench PRIVATE ${catkin_LIBRARIES})

install(TARGETS omni_driver omni_driver_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/bench_driver.sh scripts/omni_teleop scripts/omni_diagnostics
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# Next to launch/ (the launch files run it as $(dirname)/../scripts/omni_description,
# in the source tree and installed alike; rosrun still finds it).
install(PROGRAMS scripts/omni_description DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts)
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES ${PROJECT_SOURCE_DIR}/urdf/omni_robot.urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/urdf)
install(FILES ${PROJECT_SOURCE_DIR}/urdf/meshes/chassis.stl
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/urdf/meshes)
