// Bad input is a clear error, never a crash, a hang or another exception (issue 8): every input
// the fuzzers (tests/fuzz/run_fuzz.sh) ever flagged or known before, kept in tests/fuzz/regressions/, and a
// structured fuzz of the shipped scenes: every value of every shipped scene replaced in turn by
// values of the wrong sign, size or type must give a scene or a SceneError. Run under
// AddressSanitizer and UndefinedBehaviorSanitizer by .ci/run.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/JsonInclude.hpp"
#include "core/io/JsonReader.hpp"
#include "core/run/SceneSpec.hpp"
#include "scenes/SceneTypes.hpp"
#include "tests/fuzz/CsvFuzzInput.hpp"

using namespace gp;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// 0: a scene, 1: a SceneError with a message naming the file; anything else fails the test.
int parse(const std::string& text, const std::string& what) {
  try {
    (void)read_scene_text(text, "input.json");
    return 0;
  } catch (const SceneError& e) {
    INFO(what << "\n" << e.what());
    CHECK(std::string(e.what()).find("input.json") != std::string::npos);
    return 1;
  } catch (const std::exception& e) {
    FAIL_CHECK(what << ": an exception other than SceneError: " << e.what());
    return 2;
  }
}

void leaves(const json& j, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) leaves(it.value(), at / it.key(), out);
  else if (j.is_array()) {
    for (std::size_t k = 0; k < j.size(); ++k) leaves(j[k], at / k, out);
    out.push_back(at);  // the array itself too: emptied or replaced
  } else
    out.push_back(at);
}

}  // namespace

TEST_CASE("Fuzzer findings stay fixed: each kept input is refused with a message naming the input", "[fuzz]") {
  const fs::path dir = "tests/fuzz/regressions";
  REQUIRE(fs::exists(dir));
  int scenes = 0, csvs = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename() == "README.md") continue;
    const std::string name = e.path().filename().string(), text = slurp(e.path());
    INFO(e.path().string());
    if (name.rfind("csv-", 0) == 0) {
      ++csvs;
      try {
        read_csv_fuzz_input(text);
        FAIL_CHECK("accepted");
      } catch (const std::runtime_error& err) {
        INFO(err.what());
        CHECK(std::string(err.what()).find("fuzz_") == 0);  // fuzz_particles.csv: or fuzz_bonds.csv:
      }
    } else {
      ++scenes;
      CHECK(parse(text, e.path().string()) == 1);
    }
  }
  // A folder with nothing to replay would test nothing: the known hostile inputs are kept there.
  INFO(scenes << " scene inputs, " << csvs << " CSV inputs");
  CHECK(scenes >= 3);
  CHECK(csvs >= 5);
}

TEST_CASE("Hostile scene text gives a SceneError naming the file, never a crash", "[fuzz]") {
  for (const std::string& t : std::vector<std::string>{"", "{", "[]", "null", "\"scene\"", "{\"scene\": 1e999}", "{\"scene\": NaN}",
                              "{\"scene\": \"die_pressing\", \"materials\": []}", std::string(1, '\0'),
                              "{\"scene\": \"generic\", \"materials\": [{\"name\": \"a\"}, {\"name\": \"a\"}]}",
                              std::string(20000, '[') + std::string(20000, ']')})
    CHECK(parse(t, "text: " + t.substr(0, 60)) == 1);
}

TEST_CASE("Every value of the shipped scenes replaced by a wrong one gives a scene or a SceneError", "[fuzz]") {
  const std::vector<json> wrong{-1, 0, 1e308, -1e308, 1e-308, 3.5, "text", nullptr, json::array(), json::object(), true};
  long cases = 0, errors = 0;
  for (const char* file : {"scenes/porcelain/die_pressing.json", "scenes/die_pressing/loose_spheres.json",
                           "scenes/porcelain/calibration_base.json"}) {
    const json base = read_json_resolved(file);  // the shared tables (data/) are fuzzed too
    std::vector<json::json_pointer> ptrs;
    leaves(base, json::json_pointer(), ptrs);
    for (const auto& ptr : ptrs)
      for (const json& v : wrong) {
        json j = base;
        j[ptr] = v;
        const int r = parse(j.dump(), std::string(file) + ": " + ptr.to_string() + " = " + v.dump());
        ++cases;
        errors += r == 1;
        if (r == 2) return;  // one report is enough
      }
  }
  INFO(cases << " mutated scenes, " << errors << " refused");
  CHECK(cases > 1000);
  CHECK(errors > cases / 2);  // most wrong values must be caught
}
