find_package(GTest REQUIRED)
include(GoogleTest)

foreach(component safety_field grid_astar jump_point_search paper_search planner config curves footprint kinematic_search
        random_sweep)
  add_executable(test_${component} test_${component}.cpp)
  target_link_libraries(test_${component} PRIVATE bevplan::bevplan GTest::gtest GTest::gtest_main)
  gtest_discover_tests(test_${component} DISCOVERY_TIMEOUT 30)
endforeach()

# The open list is private to the library (cpp/src); its test reads the header from there.
add_executable(test_open_list test_open_list.cpp)
target_include_directories(test_open_list PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
target_link_libraries(test_open_list PRIVATE bevplan::bevplan GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_open_list DISCOVERY_TIMEOUT 30)

# The consumer project in examples/cpp, built against the installed package (not under the
# sanitizers: it links the installed, uninstrumented library).
if(NOT BEVPLAN_SANITIZE)
add_test(NAME consumer_find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/examples/cpp ${CMAKE_BINARY_DIR}/consumer)
endif()
