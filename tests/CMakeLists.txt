find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per unit, named after its header.
function(araplus_test name)
  add_executable(${name}-test ${name}-test.cpp ${ARGN})
  target_link_libraries(${name}-test PRIVATE araplus::araplus GTest::gtest GTest::gtest_main)
  target_compile_options(${name}-test PRIVATE -Wall -Wextra -Wpedantic)
  gtest_discover_tests(${name}-test DISCOVERY_TIMEOUT 60)
endfunction()

araplus_test(relation)
