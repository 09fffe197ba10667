# Simulator tests. Each test_*.cpp is one gtest executable linked
# against omni_sim; test_sim_sensors also needs Bullet's allocator hook.
find_package(Bullet REQUIRED CONFIG PATHS /usr/lib/x86_64-linux-gnu/cmake/bullet)
file(GLOB OMNI_SIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${OMNI_SIM_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  catkin_add_gtest(sim_${name} ${source})
  target_link_libraries(sim_${name} omni_sim GTest::gtest_main)
  target_include_directories(sim_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(sim_${name} SYSTEM PRIVATE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
  target_link_libraries(sim_${name} LinearMath)
endforeach()
