find_package(GTest REQUIRED)
include(GoogleTest)

# The library's internals (cpp/src) are tested too: the suites read their headers from there.
# Plain A* is the reference jump point search is held to; it lives with the tests.
add_library(bevplan_test_reference STATIC grid_astar.cpp)
target_include_directories(bevplan_test_reference PUBLIC ${PROJECT_SOURCE_DIR}/cpp/src
                                                         ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bevplan_test_reference PUBLIC bevplan::bevplan)

foreach(component safety_field grid_astar jump_point_search heading_astar planner config curves
        footprint kinematic_search random_sweep open_list speed_profile
        path_clearance trajectory_check obstacle_heuristic point_motion rolling_planner
        bin_table)
  add_executable(test_${component} test_${component}.cpp)
  target_link_libraries(test_${component} PRIVATE bevplan_test_reference GTest::gtest
                                                  GTest::gtest_main)
  gtest_discover_tests(test_${component} DISCOVERY_TIMEOUT 30)
endforeach()

# The consumer project in examples/cpp, built against the installed package (not under the
# sanitizers: it links the installed, uninstrumented library).
if(NOT BEVPLAN_SANITIZE)
add_test(NAME consumer_find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/examples/cpp ${CMAKE_BINARY_DIR}/consumer)
endif()
