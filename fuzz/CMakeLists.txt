# Fuzz targets (docs/fuzzing.md). Each target is one source that defines
# LLVMFuzzerTestOneInput and aborts on a broken invariant: linked with libFuzzer
# (clang only, ARAPLUS_FUZZ) it is a fuzzer `fuzz-NAME`; linked with replay.cpp
# (any compiler) it is `fuzz-NAME-replay`, which ctest runs on the seed corpus
# and on the saved regressions.
add_library(araplus-fuzz-harness STATIC harness.cpp)
target_link_libraries(araplus-fuzz-harness PUBLIC araplus::araplus)
target_compile_options(araplus-fuzz-harness PRIVATE -Wall -Wextra -Wpedantic)

set(fuzz_targets reader pipeline api)
foreach(name IN LISTS fuzz_targets)
  if(ARAPLUS_FUZZ)
    add_executable(fuzz-${name} ${name}.cpp)
    target_link_options(fuzz-${name} PRIVATE -fsanitize=fuzzer)
    set(builds fuzz-${name})
  else()
    set(builds "")
  endif()
  if(ARAPLUS_TESTS)
    add_executable(fuzz-${name}-replay ${name}.cpp replay.cpp)
    list(APPEND builds fuzz-${name}-replay)
    add_test(NAME fuzz-${name}-replay
      COMMAND fuzz-${name}-replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
              ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  foreach(target IN LISTS builds)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
    target_link_libraries(${target} PRIVATE araplus-fuzz-harness)
  endforeach()
endforeach()
# The pipeline checks the command line's answers too.
if(TARGET fuzz-pipeline)
  target_link_libraries(fuzz-pipeline PRIVATE ara-commands)
endif()
if(TARGET fuzz-pipeline-replay)
  target_link_libraries(fuzz-pipeline-replay PRIVATE ara-commands)
endif()
