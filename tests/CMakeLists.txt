find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per unit, named after its header.
function(araplus_test name)
  add_executable(${name}-test ${name}-test.cpp ${ARGN})
  target_link_libraries(${name}-test PRIVATE araplus::araplus GTest::gmock GTest::gtest_main)
  target_compile_options(${name}-test PRIVATE -Wall -Wextra -Wpedantic)
  gtest_discover_tests(${name}-test DISCOVERY_TIMEOUT 60)
endfunction()

araplus_test(relation)
araplus_test(anchored)
araplus_test(bound)
araplus_test(edges)
araplus_test(potentials)
araplus_test(stn)
araplus_test(network)
araplus_test(packed)
araplus_test(solve)
araplus_test(match)
araplus_test(describe)
araplus_test(rect-index)  # the labeller's index (src/rect_index.h)
add_test(NAME cli-solve COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_solve_test.py --ara $<TARGET_FILE:ara>)
araplus_test(reader)
target_compile_definitions(reader-test PRIVATE ARAPLUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# `ara check` end to end: the examples, malformed files, JSON and exit codes.
add_test(NAME cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py --ara $<TARGET_FILE:ara>)

# The reader end to end: read errors, limits on streamed inputs (time and
# memory), `objects` and `axis`, through `ara check`.
add_test(NAME cli-reader
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_reader_test.py --ara $<TARGET_FILE:ara>)
add_test(NAME cli-hostile
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_hostile_test.py --ara $<TARGET_FILE:ara>)

# The property test against z3 (Debian's libz3-dev, installed by scripts/setup.sh).
find_path(Z3_INCLUDE_DIR z3++.h REQUIRED)
find_library(Z3_LIBRARY z3 REQUIRED)
araplus_test(oracle)
target_include_directories(oracle-test SYSTEM PRIVATE ${Z3_INCLUDE_DIR})
target_link_libraries(oracle-test PRIVATE ${Z3_LIBRARY})

# The installed package works for a consumer (not under sanitizers: the consumer
# would need their runtime too).
if(NOT ARAPLUS_SANITIZE)
  add_test(NAME find-package
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/find-package-test.sh ${PROJECT_BINARY_DIR})
endif()

# Layers: no header includes one from a higher layer of docs/design.md.
add_test(NAME include-graph
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/include-graph-test.py ${PROJECT_SOURCE_DIR})

# Layout: every C++ file follows .clang-format.
find_program(CLANG_FORMAT clang-format REQUIRED)
add_test(NAME format
  COMMAND bash -c "cd '${PROJECT_SOURCE_DIR}' && find include src tools tests bench python fuzz -name '*.cpp' -o -name '*.h' 2>/dev/null | xargs '${CLANG_FORMAT}' --dry-run --Werror"
)
araplus_test(closure ${PROJECT_SOURCE_DIR}/bench/generator.cpp)
araplus_test(johnson ${PROJECT_SOURCE_DIR}/bench/generator.cpp)
araplus_test(lazy ${PROJECT_SOURCE_DIR}/bench/generator.cpp)

# Recovery: rigidity (checked against z3 optimisation), culprit search, `ara recover`.
araplus_test(recover)
target_include_directories(recover-test SYSTEM PRIVATE ${Z3_INCLUDE_DIR})
target_link_libraries(recover-test PRIVATE ${Z3_LIBRARY})
target_compile_definitions(recover-test PRIVATE ARAPLUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME cli-recover
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_recover_test.py --ara $<TARGET_FILE:ara>)

if(ARAPLUS_BENCH)
  add_test(NAME cli-render
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_render_test.py --ara $<TARGET_FILE:ara>
      --write-scene $<TARGET_FILE:write-scene>)
else()
  add_test(NAME cli-render
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_render_test.py --ara $<TARGET_FILE:ara>)
endif()

# Every output shown in the docs is the program's (regenerate them with
# `python3 tests/docs_test.py --ara build/ara --update`).
add_test(NAME docs
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py --ara $<TARGET_FILE:ara>)

# The command line's contract as a whole: JSON Schema (docs/ara-result.schema.json)
# on every example and on random scenes of bench/write-scene, text against JSON,
# options per command, checked writes, plurals and 1-D words.
if(ARAPLUS_BENCH)
  add_test(NAME cli-contract
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_contract_test.py --ara $<TARGET_FILE:ara>
      --write-scene $<TARGET_FILE:write-scene>)
endif()

# docs/library.md: every example is compiled against the library and run from the
# project's root; its output must be the one the page shows.
set(doc_examples ${CMAKE_CURRENT_BINARY_DIR}/doc-examples)
execute_process(
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_examples.py extract
          ${PROJECT_SOURCE_DIR}/docs/library.md ${doc_examples}
  COMMAND_ERROR_IS_FATAL ANY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/library.md)
file(STRINGS ${doc_examples}/examples.txt doc_example_names)
foreach(name IN LISTS doc_example_names)
  add_executable(doc-${name} ${doc_examples}/${name}.cpp)
  target_link_libraries(doc-${name} PRIVATE araplus::araplus)
  target_compile_options(doc-${name} PRIVATE -Wall -Wextra -Wpedantic)
  add_test(NAME doc-${name}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_examples.py run
            $<TARGET_FILE:doc-${name}> ${doc_examples}/${name}.out
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()

# The Python bindings (python/): pytest through ctest, against the same `ara`.
# Under the sanitizers the extension would need libasan preloaded into python3,
# which also reports the interpreter's own allocations: run in Release only.
if(ARAPLUS_PYTHON AND NOT ARAPLUS_SANITIZE)
  set(write_scene "")
  if(ARAPLUS_BENCH)
    set(write_scene $<TARGET_FILE:write-scene>)
  endif()
  add_test(NAME python
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests
      --ara $<TARGET_FILE:ara> --source ${PROJECT_SOURCE_DIR}
      --write-scene=${write_scene}
      --build ${PROJECT_BINARY_DIR})
  set_tests_properties(python PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()

# Every conflict with its amount, the least relaxation checked against z3.
araplus_test(conflicts)
target_include_directories(conflicts-test SYSTEM PRIVATE ${Z3_INCLUDE_DIR})
target_link_libraries(conflicts-test PRIVATE ${Z3_LIBRARY})

# The disjunction search: verdicts, scenarios, irreducible conflicts.
araplus_test(search)
