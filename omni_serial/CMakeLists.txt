# omni_serial: the host's serial link to the master microcontroller (the
# SerialRobot backend over omni_protocol and termios). No ROS, no Bullet: the
# emulator lives beside the simulator (omni_sim). The host side talks termios directly (docs/serial_protocol.md,
# "Why termios": Debian 12's libcxx-serial-dev ships a header that includes a
# file the package lacks, and LibSerial 1.0's SerialPort aborts the process
# from its destructor once the device has disappeared).
add_library(omni_serial
  src/link_session.cpp
  src/serial_robot.cpp)
target_include_directories(omni_serial PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(Threads REQUIRED)
target_link_libraries(omni_serial PUBLIC omni_io omni_core omni_protocol PRIVATE Threads::Threads)
set_target_properties(omni_serial PROPERTIES POSITION_INDEPENDENT_CODE ON)

install(TARGETS omni_serial
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/omni_serial DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

# Telemetry rate, loss and set-point latency through a pty against the
# emulator (docs/serial_protocol.md); needs the simulator's emulator.
if(TARGET omni_mcu_emulator)
  add_executable(omni_serial_bench bench/serial_bench.cpp)
  target_link_libraries(omni_serial_bench PRIVATE omni_serial)
  target_compile_definitions(omni_serial_bench PRIVATE OMNI_MCU_EMULATOR_PATH="$<TARGET_FILE:omni_mcu_emulator>")
  add_dependencies(omni_serial_bench omni_mcu_emulator)
endif()
