// libFuzzer target: arbitrary bytes as a scenario file. Rejection with a
// ScenarioError is the expected outcome for bad input; anything else that
// escapes, a broken invariant, a sanitizer report, a hang or a huge allocation
// is a bug. The body is shared with tests/test_fuzz_regressions.cpp.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string_view>
#include <typeinfo>

#include "exercise_scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const flocksim::fuzz::Outcome outcome = flocksim::fuzz::exercise_scenario(text);
    if (!outcome.violation.empty()) {
      std::fprintf(stderr, "fuzz_scenario: %s\n", outcome.violation.c_str());
      __builtin_trap();
    }
  } catch (const std::exception& e) {
    // Named here rather than left to std::terminate so the report says which
    // exception escaped and why, next to libFuzzer's crash artifact.
    std::fprintf(stderr, "fuzz_scenario: uncaught %s: %s\n", typeid(e).name(), e.what());
    __builtin_trap();
  }
  return 0;
}
