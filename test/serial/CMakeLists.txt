# Serial link tests: the port and the link session in-process, and end-to-end
# tests through a pseudo-terminal against the omni_mcu_emulator process (run
# by test/support/omni_test/emulator_process.hpp).
find_package(Bullet REQUIRED CONFIG PATHS /usr/lib/x86_64-linux-gnu/cmake/bullet)
file(GLOB OMNI_SERIAL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${OMNI_SERIAL_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  catkin_add_gtest(serial_${name} ${source})
  # catkin_add_gtest() ignores a TIMEOUT argument; set it on catkin's ctest entry.
  set_tests_properties(_ctest_omni_robot_gtest_serial_${name} PROPERTIES TIMEOUT 240)
  target_link_libraries(serial_${name} omni_serial omni_host omni_sim GTest::gtest_main)
  target_include_directories(serial_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(serial_${name} PRIVATE OMNI_MCU_EMULATOR_PATH="$<TARGET_FILE:omni_mcu_emulator>")
  add_dependencies(serial_${name} omni_mcu_emulator)
endforeach()
