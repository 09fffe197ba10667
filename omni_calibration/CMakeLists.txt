# omni_calibration: the robot's calibration above the host layer
# (docs/calibration.md): the calibration file (its text, checks and how it is
# applied to a HostConfig), the measurements file of `omni calibrate
# --measurements`, the routine driven through omni_host's DriveSupervisor,
# and the fit of the follower, gyro, accelerometer and magnetometer errors. Used by `omni calibrate`, `omni run --calibration` and
# the ROS driver's ~calibration_file. No ROS.
add_library(omni_calibration STATIC
  src/calibration.cpp
  src/calibration_fit.cpp
  src/calibration_routine.cpp
  src/measurements_file.cpp)
target_include_directories(omni_calibration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(omni_calibration PUBLIC omni_host omni_core omni_io omni_config)
set_target_properties(omni_calibration PROPERTIES POSITION_INDEPENDENT_CODE ON)
