# omni_serial: the host's serial link to the master microcontroller: the one
# serial port (SerialPort, termios), the pure protocol session (LinkSession)
# and the SerialRobot backend over both. No ROS, no Bullet: the emulator is
# its own component (omni_emulator). The port talks termios directly
# (docs/serial_protocol.md, "Why termios": Debian 12's libcxx-serial-dev ships
# a header that includes a file the package lacks, and LibSerial 1.0's
# SerialPort aborts the process from its destructor once the device has
# disappeared).
add_library(omni_serial
  src/serial_port.cpp
  src/link_session.cpp
  src/serial_robot.cpp)
target_include_directories(omni_serial PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(Threads REQUIRED)
target_link_libraries(omni_serial PUBLIC omni_io omni_core omni_protocol PRIVATE Threads::Threads)
# The firmware's gain check (omni_fw/wheel_loop_check.hpp, header-only).
target_include_directories(omni_serial PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/firmware/core/include>)
set_target_properties(omni_serial PROPERTIES POSITION_INDEPENDENT_CODE ON)

install(TARGETS omni_serial
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/omni_serial DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
