# Firmware tests (issue 10): the portable drivers compiled for the host
# against fakes, and the firmware image itself (size budget, QEMU).
add_library(omni_fw_drivers_host STATIC ${PROJECT_SOURCE_DIR}/firmware/drivers/src/mpu9250.cpp)
target_include_directories(omni_fw_drivers_host PUBLIC ${PROJECT_SOURCE_DIR}/firmware/drivers/include)

foreach(name test_counter_extender test_hbridge test_mpu9250)
  catkin_add_gtest(firmware_${name} ${name}.cpp)
  target_link_libraries(firmware_${name} omni_fw_drivers_host GTest::gtest_main)
  target_include_directories(firmware_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()

# The release image (built by `make firmware`, which `make test` runs first)
# within 64 KiB of flash and 16 KiB of RAM.
set(OMNI_FIRMWARE_ELF ${PROJECT_SOURCE_DIR}/firmware/build/omni_firmware.elf)
add_test(NAME firmware_size_budget
  COMMAND ${PROJECT_SOURCE_DIR}/firmware/check_size.sh ${OMNI_FIRMWARE_ELF} 65536 16384)

# The release image booted in QEMU (netduinoplus2), driven over its USART1 pty.
catkin_add_gtest(firmware_test_qemu_firmware test_qemu_firmware.cpp)
set_tests_properties(_ctest_omni_robot_gtest_firmware_test_qemu_firmware PROPERTIES TIMEOUT 300)
target_link_libraries(firmware_test_qemu_firmware omni_serial GTest::gtest_main)
target_compile_definitions(firmware_test_qemu_firmware PRIVATE
  OMNI_FIRMWARE_ELF="${OMNI_FIRMWARE_ELF}"
  OMNI_RUN_QEMU="${PROJECT_SOURCE_DIR}/firmware/run_qemu.sh"
  OMNI_CLI_PATH="$<TARGET_FILE:omni>")
add_dependencies(firmware_test_qemu_firmware omni)
