cmake_minimum_required(VERSION 3.20)
project(araplus VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Before any target: the install include path below reads its variables.
include(GNUInstallDirs)

option(ARAPLUS_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(ARAPLUS_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(ARAPLUS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ARAPLUS_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; implies the sanitizers)" OFF)

# GCC 12 (Debian 12's) warns -Wrestrict, wrongly, where std::string's operator+
# and insert are inlined (GCC bug 105329), in tests/, bench/, fuzz/ and the
# Python module's link. Off for that compiler only; every other warning stays on.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(ARAPLUS_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ARAPLUS_FUZZ needs clang++ (libFuzzer): configure with CXX=clang++")
endif()
if(ARAPLUS_SANITIZE OR ARAPLUS_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ARAPLUS_FUZZ)
  # Coverage feedback for libFuzzer from every library, not only the targets.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_library(araplus
  src/relation.cpp
  src/bound.cpp
  src/names.cpp
  src/edges.cpp
  src/potentials.cpp
  src/stn.cpp
  src/anchored.cpp
  src/closure.cpp
  src/johnson.cpp
  src/network.cpp
  src/packed.cpp
  src/problem.cpp
  src/reader.cpp
  src/explain.cpp
  src/solve.cpp
  src/match.cpp
  src/describe.cpp
  src/render.cpp
  src/rigidity.cpp
  src/recover.cpp
  src/conflicts.cpp
  src/search.cpp
)
add_library(araplus::araplus ALIAS araplus)
target_include_directories(araplus PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(araplus PUBLIC cxx_std_20)
target_compile_options(araplus PRIVATE -Wall -Wextra -Wpedantic)
# Messages and numbers are formatted with fmt (Debian's libfmt-dev); the installed
# package finds it again (cmake/araplusConfig.cmake.in).
find_package(fmt REQUIRED)
target_link_libraries(araplus PRIVATE fmt::fmt)

# The command line: options by CLI11, JSON by nlohmann-json, text by fmt (Debian's
# libcli11-dev, nlohmann-json3-dev).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# The commands themselves (each answers a Problem) are an internal library, so
# that the Python bindings give exactly the command line's JSON (python/cli.cpp).
add_library(ara-commands STATIC tools/ara/values.cpp tools/ara/output.cpp
  tools/ara/report.cpp tools/ara/check.cpp tools/ara/solve.cpp tools/ara/recover.cpp
  tools/ara/render.cpp tools/ara/scenario.cpp)
target_include_directories(ara-commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools/ara)
target_compile_options(ara-commands PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(ara-commands PUBLIC araplus::araplus nlohmann_json::nlohmann_json fmt::fmt)
add_executable(ara tools/ara/main.cpp tools/ara/heap.cpp)
target_compile_options(ara PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(ara PRIVATE ara-commands CLI11::CLI11)

# The Python package `araplus` (python/, docs/python.md), from Debian's pybind11
# against the system python3.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
include(CMakeDependentOption)
cmake_dependent_option(ARAPLUS_PYTHON "Build the Python bindings" ON "pybind11_FOUND" OFF)
if(ARAPLUS_PYTHON)
  # Both libraries go into a shared Python extension.
  set_target_properties(araplus ara-commands PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS araplus EXPORT araplusTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS ara RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/araplus DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT araplusTargets NAMESPACE araplus::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/araplus)
configure_package_config_file(cmake/araplusConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/araplusConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/araplus)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/araplusConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/araplusConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/araplusConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/araplus)

if(ARAPLUS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ARAPLUS_BENCH)
  add_subdirectory(bench)
endif()
if(ARAPLUS_FUZZ OR ARAPLUS_TESTS)
  add_subdirectory(fuzz)
endif()
