# A vehicle-software style consumer: links the installed C++ library, no Python anywhere.
cmake_minimum_required(VERSION 3.18)
project(bevplan_example LANGUAGES CXX)

find_package(bevplan 0.1 REQUIRED)

add_executable(bevplan_example main.cpp)
target_link_libraries(bevplan_example PRIVATE bevplan::bevplan)
