// libFuzzer target over the scene parser and validator (read_scene_text): any text must give a
// scene or a SceneError (the clear, exit-code-2 error). Anything else (another exception, a
// crash, an ASan/UBSan report, a hang) is a finding: the input that caused it goes into
// tests/fuzz/regressions/, which tests/scenes/test_fuzz_regressions.cpp replays on every build.
// Build and run: tests/fuzz/run_fuzz.sh [seconds] (clang, libclang-rt-14-dev).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/io/JsonReader.hpp"
#include "core/run/SceneSpec.hpp"
#include "scenes/SceneTypes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)gp::read_scene_text(text, "fuzz.json");
  } catch (const gp::SceneError&) {
    // the expected answer to bad input
  }
  return 0;
}
