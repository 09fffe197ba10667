# omni_serial: the serial link to the master microcontroller (protocol,
# parser, the SerialRobot backend) and the microcontroller emulator on a pty.
# No ROS. The host side talks termios directly (docs/serial_protocol.md,
# "Why termios": Debian 12's libcxx-serial-dev ships a header that includes a
# file the package lacks, and LibSerial 1.0's SerialPort aborts the process
# from its destructor once the device has disappeared).
add_library(omni_serial
  src/protocol.cpp
  src/parser.cpp
  src/link_session.cpp
  src/serial_robot.cpp
  src/mcu_emulator.cpp)
target_include_directories(omni_serial PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(Threads REQUIRED)
target_link_libraries(omni_serial PUBLIC omni_io omni_core PRIVATE omni_sim Threads::Threads util)
set_target_properties(omni_serial PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(omni_mcu_emulator src/emulator_main.cpp)
target_link_libraries(omni_mcu_emulator PRIVATE omni_serial)

install(TARGETS omni_serial omni_mcu_emulator
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/omni_serial DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

# Telemetry rate, loss and set-point latency through a pty (docs/serial_protocol.md).
add_executable(omni_serial_bench bench/serial_bench.cpp)
target_link_libraries(omni_serial_bench PRIVATE omni_serial)
target_compile_definitions(omni_serial_bench PRIVATE OMNI_MCU_EMULATOR_PATH="$<TARGET_FILE:omni_mcu_emulator>")
add_dependencies(omni_serial_bench omni_mcu_emulator)
