# The microcontroller emulator (omni_emulator): its flags in-process, and the
# omni_mcu_emulator process (exit codes, signals, --start) through a pty
# (test/support/omni_test/emulator_process.hpp runs it).
file(GLOB OMNI_EMULATOR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${OMNI_EMULATOR_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  if(name STREQUAL "test_pil" AND NOT TARGET omni)
    continue()  # drives `omni run` and `omni probe`: needs the omni command
  endif()
  catkin_add_gtest(emulator_${name} ${source})
  # catkin_add_gtest() ignores a TIMEOUT argument; set it on catkin's ctest entry.
  set_tests_properties(_ctest_omni_robot_gtest_emulator_${name} PROPERTIES TIMEOUT 240)
  target_link_libraries(emulator_${name} omni_emulator omni_serial GTest::gtest_main)
  target_compile_definitions(emulator_${name} PRIVATE OMNI_MCU_EMULATOR_PATH="$<TARGET_FILE:omni_mcu_emulator>")
  add_dependencies(emulator_${name} omni_mcu_emulator)
endforeach()

# Processor in the loop (test_pil.cpp): `omni mcu-emulator --firmware` on the
# image `make firmware` builds (`make test` runs it first).
if(TARGET emulator_test_pil)
  target_compile_definitions(emulator_test_pil PRIVATE
    OMNI_FIRMWARE_PIL_ELF="${PROJECT_SOURCE_DIR}/firmware/build/omni_firmware_pil.elf"
    OMNI_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    OMNI_CLI_EXE="$<TARGET_FILE:omni>")
  add_dependencies(emulator_test_pil omni)
  # Lock-step makes its results independent of QEMU's pace, not its run time:
  # about 75 s on an idle machine, 215 s for the square alone beside a
  # two-job compile (real-time factor 0.1). A hang still ends here.
  set_tests_properties(_ctest_omni_robot_gtest_emulator_test_pil PROPERTIES TIMEOUT 900)
endif()
