# The helpers every suite shares (test/support/omni_test/: temporary
# directories, commands and their output, JSON numbers, the emulator process).
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/support)

# Core unit tests: every test/core/test_*.cpp is one gtest executable.
file(GLOB OMNI_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/test_*.cpp)
foreach(source ${OMNI_CORE_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  catkin_add_gtest(core_${name} ${source})
  target_link_libraries(core_${name} omni_core GTest::gtest_main)
  target_include_directories(core_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()

# A plain CMake project that find_package()s omni_core from the install tree.
add_test(NAME omni_core_install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DINSTALL_PREFIX=${CMAKE_INSTALL_PREFIX}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DBINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_build
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)

add_subdirectory(config)
# The protocol and the firmware core have no optional dependencies.
add_subdirectory(protocol)
add_subdirectory(firmware)

# Each suite needs its component's target (a component switched off, or left
# out for a missing requirement, takes its tests with it).
set(OMNI_TEST_TARGET_sim omni_sim)
# the route tests compare with the simulator; the link tests run the emulator
set(OMNI_TEST_TARGET_serial omni_serial omni_host omni_sim omni_emulator)
set(OMNI_TEST_TARGET_emulator omni_emulator omni_serial)
set(OMNI_TEST_TARGET_host omni_host)
set(OMNI_TEST_TARGET_calibration omni_calibration)
set(OMNI_TEST_TARGET_cli omni_cli_lib)
set(OMNI_TEST_TARGET_ros omni_ros_edge omni_emulator)  # the driver-shutdown test runs the emulator
foreach(subdir sim serial emulator host calibration cli ros)
  set(have_targets TRUE)
  foreach(target ${OMNI_TEST_TARGET_${subdir}})
    if(NOT TARGET ${target})
      set(have_targets FALSE)
    endif()
  endforeach()
  if(have_targets AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${subdir}/CMakeLists.txt)
    add_subdirectory(${subdir})
  endif()
endforeach()
# The docs' command lines run the installed omni (and its mcu-emulator).
if(TARGET omni AND TARGET omni_emulator)
  add_subdirectory(docs)
endif()
