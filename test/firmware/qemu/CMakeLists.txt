# The release image (firmware/build/omni_firmware.elf, built by `make
# firmware`, which `make test` runs first): its size budget, and the image
# booted in QEMU (netduinoplus2), driven over its USART1 pty.
set(OMNI_FIRMWARE_ELF ${PROJECT_SOURCE_DIR}/firmware/build/omni_firmware.elf)
add_test(NAME firmware_size_budget
  COMMAND ${PROJECT_SOURCE_DIR}/firmware/check_size.sh ${OMNI_FIRMWARE_ELF} 65536 16384)

if(TARGET omni AND TARGET omni_serial)
  catkin_add_gtest(firmware_test_qemu_firmware test_qemu_firmware.cpp)
  set_tests_properties(_ctest_omni_robot_gtest_firmware_test_qemu_firmware PROPERTIES TIMEOUT 300)
  target_link_libraries(firmware_test_qemu_firmware omni_serial GTest::gtest_main)
  target_include_directories(firmware_test_qemu_firmware PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(firmware_test_qemu_firmware PRIVATE
    OMNI_FIRMWARE_ELF="${OMNI_FIRMWARE_ELF}"
    OMNI_RUN_QEMU="${PROJECT_SOURCE_DIR}/firmware/run_qemu.sh"
    OMNI_CLI_PATH="$<TARGET_FILE:omni>")
  add_dependencies(firmware_test_qemu_firmware omni)
endif()
