# libFuzzer targets (docs/fuzzing.md). libFuzzer ships with clang only; the
# `fuzz` preset selects clang++-14 and instruments the library with
# -fsanitize=fuzzer-no-link,address,undefined through CMAKE_CXX_FLAGS.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "FLOCKSIM_BUILD_FUZZERS needs clang (libFuzzer); use the `fuzz` preset")
endif()

add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE flocksim::flocksim)
target_include_directories(fuzz_scenario PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(fuzz_scenario PRIVATE -Wall -Wextra -Wpedantic -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
