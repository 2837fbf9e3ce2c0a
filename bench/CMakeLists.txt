# `bench` builds every benchmark; one small target per file below.
add_custom_target(bench)

# The suite of issue 5: the reference table's workloads, the closure kernel
# against the plain loop, the paper's scene end to end.
find_package(benchmark REQUIRED)
file(READ ${PROJECT_SOURCE_DIR}/examples/table-setting.ara SCENE_TEXT)
configure_file(scene.h.in ${CMAKE_CURRENT_BINARY_DIR}/scene.h @ONLY)
add_executable(suite-bench suite-bench.cpp generator.cpp)
target_include_directories(suite-bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(suite-bench PRIVATE araplus::araplus benchmark::benchmark)
target_compile_options(suite-bench PRIVATE -Wall -Wextra -Wpedantic)
add_dependencies(bench suite-bench)

# A scene of the random family as a `.ara` file (for `ara check` on large scenes).
add_executable(write-scene write-scene.cpp generator.cpp)
target_link_libraries(write-scene PRIVATE araplus::araplus)
target_compile_options(write-scene PRIVATE -Wall -Wextra -Wpedantic)
add_dependencies(bench write-scene)

# The culprit search against the reference enumeration (issue 4).
find_package(benchmark REQUIRED)
add_executable(recover-bench recover-bench.cpp)
target_link_libraries(recover-bench PRIVATE araplus::araplus benchmark::benchmark)
target_compile_options(recover-bench PRIVATE -Wall -Wextra -Wpedantic)
add_dependencies(bench recover-bench)

# The centred solution's growth, n = 10 ... 400 objects (issue 3).
find_package(benchmark REQUIRED)
add_executable(solve-bench solve-bench.cpp)
target_link_libraries(solve-bench PRIVATE araplus::araplus benchmark::benchmark)
target_compile_options(solve-bench PRIVATE -Wall -Wextra -Wpedantic)
add_dependencies(bench solve-bench)

# The hostile shapes of issue 14: ordered label correcting against FIFO.
add_executable(hostile-bench hostile-bench.cpp)
target_link_libraries(hostile-bench PRIVATE araplus::araplus benchmark::benchmark)
target_compile_options(hostile-bench PRIVATE -Wall -Wextra -Wpedantic)
add_dependencies(bench hostile-bench)

# The disjunction search against z3 and chronological backtracking (issue 10).
find_path(Z3_INCLUDE_DIR z3++.h REQUIRED)
find_library(Z3_LIBRARY z3 REQUIRED)
add_executable(disjunction-bench disjunction-bench.cpp)
target_include_directories(disjunction-bench SYSTEM PRIVATE ${Z3_INCLUDE_DIR})
target_link_libraries(disjunction-bench PRIVATE araplus::araplus ${Z3_LIBRARY})
target_compile_options(disjunction-bench PRIVATE -Wall -Wextra -Wpedantic)
add_dependencies(bench disjunction-bench)
