# A consumer of an installed araplus: find_package, link, run.
cmake_minimum_required(VERSION 3.20)
project(araplus_consumer LANGUAGES CXX)
find_package(araplus 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE araplus::araplus)
