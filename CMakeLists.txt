cmake_minimum_required(VERSION 3.18)

# The version is defined once, in pyproject.toml; scikit-build-core passes it in, a plain CMake
# build reads it from there.
if(DEFINED SKBUILD_PROJECT_VERSION)
  set(BEVPLAN_VERSION "${SKBUILD_PROJECT_VERSION}")
else()
  file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml" _version_line REGEX "^version = ")
  string(REGEX REPLACE "^version = \"([0-9.]+)\".*" "\\1" BEVPLAN_VERSION "${_version_line}")
endif()

project(bevplan VERSION ${BEVPLAN_VERSION} LANGUAGES CXX)

option(BEVPLAN_BUILD_PYTHON "Build the pybind11 module bevplan._core" OFF)
option(BEVPLAN_BUILD_TESTS "Build the C++ tests (gtest) and register them with ctest" OFF)
option(BEVPLAN_BUILD_BENCHMARKS "Build the C++ benchmarks in benchmarks/cpp" OFF)
option(BEVPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

option(BEVPLAN_SANITIZE_THREAD "Build with ThreadSanitizer (the paper search's helper thread)" OFF)

if(BEVPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(BEVPLAN_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread)
  add_link_options(-fsanitize=thread)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)

find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

add_library(bevplan
  cpp/src/errors.cpp
  cpp/src/grid_view.cpp
  cpp/src/config.cpp
  cpp/src/safety_field.cpp
  cpp/src/jump_point_search.cpp
  cpp/src/grid_bits.cpp
  cpp/src/heading_astar.cpp
  cpp/src/rolling_planner.cpp
  cpp/src/relaxed_cost_to_go.cpp
  cpp/src/planner.cpp
  cpp/src/plan_result.cpp
  cpp/src/footprint.cpp
  cpp/src/row_obstacles.cpp
  cpp/src/windowed_distance.cpp
  cpp/src/huge_pages.cpp
  cpp/src/curves.cpp
  cpp/src/obstacle_heuristic.cpp
  cpp/src/kinematic_search.cpp
  cpp/src/goal.cpp
  cpp/src/speed_profile.cpp
  cpp/src/trajectory_check.cpp
  cpp/src/point_motion.cpp
)
add_library(bevplan::bevplan ALIAS bevplan)
target_compile_features(bevplan PUBLIC cxx_std_17)
set_target_properties(bevplan PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_EXTENSIONS OFF)
target_include_directories(bevplan PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bevplan PUBLIC opencv_core opencv_imgproc Eigen3::Eigen Threads::Threads)
target_compile_options(bevplan PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)

include(CMakePackageConfigHelpers)

# C++ package: headers, library and CMake config, so that find_package(bevplan) works.
install(TARGETS bevplan EXPORT bevplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT cpp
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT cpp)
install(DIRECTORY cpp/include/bevplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT cpp)
install(EXPORT bevplanTargets NAMESPACE bevplan:: FILE bevplanTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bevplan COMPONENT cpp)
configure_package_config_file(cmake/bevplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/bevplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bevplan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bevplanConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bevplanConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/bevplanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bevplan COMPONENT cpp)

if(BEVPLAN_BUILD_PYTHON)
  find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core MODULE bindings/core.cpp)
  target_link_libraries(_core PRIVATE bevplan::bevplan)
  target_compile_definitions(_core PRIVATE BEVPLAN_VERSION="${PROJECT_VERSION}")
  install(TARGETS _core LIBRARY DESTINATION bevplan COMPONENT python)
endif()

if(BEVPLAN_BUILD_BENCHMARKS)
  add_executable(field_bench benchmarks/cpp/field_bench.cpp)
  target_link_libraries(field_bench PRIVATE bevplan::bevplan)
endif()

if(BEVPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
