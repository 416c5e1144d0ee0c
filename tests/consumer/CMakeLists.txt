# An application outside the covariant tree that uses it as a library: its main.cpp is the
# README's C++ example, written beside this file by tests/consumer_test.cmake.
cmake_minimum_required(VERSION 3.25)
project(covariant_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(covariant 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE covariant::covariant)
