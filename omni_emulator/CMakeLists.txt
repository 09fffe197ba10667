# omni_emulator: the master microcontroller emulated on a pseudo-terminal
# (docs/serial_protocol.md, "The emulator"): the robot's firmware on the
# simulator's plant (omni_sim's Sitl) behind an emulated UART, with fault
# injection. The only component with pty code (openpty: -lutil); the pty's raw
# mode is the serial port's (omni_serial's setRawMode). No ROS.
add_library(omni_emulator
  src/options.cpp
  src/pty_port.cpp
  src/fault_injection.cpp
  src/uart_line.cpp
  src/truth_writer.cpp
  src/boot.cpp
  src/emulator.cpp
  src/signals.cpp
  src/mcu_emulator.cpp
  src/qemu_process.cpp
  src/pil_emulator.cpp)
target_include_directories(omni_emulator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(omni_emulator
  PUBLIC omni_sim omni_protocol
  PRIVATE omni_config omni_serial util)
set_target_properties(omni_emulator PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(omni_mcu_emulator src/emulator_main.cpp)
target_link_libraries(omni_mcu_emulator PRIVATE omni_emulator)

# Telemetry rate, loss and set-point latency of the host's serial link
# (omni_serial) through a pty against the emulator.
add_executable(omni_serial_bench ${PROJECT_SOURCE_DIR}/omni_serial/bench/serial_bench.cpp)
target_link_libraries(omni_serial_bench PRIVATE omni_serial)
target_compile_definitions(omni_serial_bench PRIVATE
  OMNI_MCU_EMULATOR_PATH="$<TARGET_FILE:omni_mcu_emulator>")
add_dependencies(omni_serial_bench omni_mcu_emulator)

install(TARGETS omni_emulator omni_mcu_emulator
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/omni_emulator DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
