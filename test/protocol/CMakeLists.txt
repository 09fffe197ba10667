# Protocol unit tests (omni_protocol: CRC, COBS, layouts, the frame parser);
# no serial port, no simulator.
file(GLOB OMNI_PROTOCOL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${OMNI_PROTOCOL_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  catkin_add_gtest(protocol_${name} ${source})
  target_link_libraries(protocol_${name} omni_protocol GTest::gtest_main)
endforeach()
