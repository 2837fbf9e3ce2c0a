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

# The installed package works for a consumer (not under sanitizers: the consumer
# would need their runtime too).
if(NOT ARAPLUS_SANITIZE)
  add_test(NAME find-package
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/find-package-test.sh ${PROJECT_BINARY_DIR})
endif()

# Layout: every C++ file follows .clang-format.
find_program(CLANG_FORMAT clang-format REQUIRED)
add_test(NAME format
  COMMAND bash -c "cd '${PROJECT_SOURCE_DIR}' && find include src tools tests bench python -name '*.cpp' -o -name '*.h' 2>/dev/null | xargs '${CLANG_FORMAT}' --dry-run --Werror"
)
