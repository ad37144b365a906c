// The crush scene type (one bonded granule between two plates): a run stopped half-way through the
// crush, after bonds have begun to break, and resumed gives the uninterrupted run's series bit for
// bit (the bonds' yield and fracture state, the contacts' history and the plates' motion all come
// back from the checkpoint).
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <omp.h>

#include "core/io/JsonReader.hpp"
#include "core/run/SceneRunner.hpp"
#include "scenes/SceneTypes.hpp"
#include "tests/TestRuns.hpp"

using namespace gp;

namespace {
// The shipped porcelain granule coarse-grained to 60 primaries, crushed by `displacement`.
SceneSpec small_crush(double displacement, const json& output) {
  std::ifstream in("scenes/granule/crush.json");
  REQUIRE(in);
  json j = json::parse(in);
  j["particles"]["granule"]["target_count"] = 60;
  j["crush"]["max_displacement_m"] = displacement;
  if (!output.is_null()) j["output"] = output;
  // Includes are resolved relative to the file, so the text keeps the shipped scene's folder.
  return read_scene_text(j.dump(), "scenes/granule/crush_small.json");
}
}  // namespace

TEST_CASE("A granule crush stopped half-way and resumed gives the uninterrupted run's series bit for bit",
          "[scene][crush][checkpoint]") {
  omp_set_num_threads(1);
  // Crushed by 50 um: about 25,000 steps, with bonds breaking in the second half.
  const SceneSpec spec = small_crush(5e-5, {{"series_interval_s", 2e-6}});
  BuiltScene b = build_scene(spec, make_scene_controller(spec));
  const RunOutcome whole = test::run_quietly(spec, b, (std::filesystem::temp_directory_path() / "gp_crush_whole").string());
  REQUIRE(whole.summary.at("bonds_broken") > 0);
  test::check_resumes_bit_for_bit(spec, whole, -1, (std::filesystem::temp_directory_path() / "gp_crush_parts").string(),
                                  scene_types());
}

TEST_CASE("A run's summary says where its time went: each phase's share, adding up to the whole", "[scene][crush][timing]") {
  omp_set_num_threads(1);
  const SceneSpec spec = small_crush(1e-5, nullptr);
  BuiltScene b = build_scene(spec, make_scene_controller(spec));
  RunOptions opt;
  opt.out_dir = (std::filesystem::temp_directory_path() / "gp_crush_timing").string();
  opt.quiet = true;
  std::ostringstream log;
  REQUIRE(run_scene(spec, b, opt, log).exit_code == 0);
  const std::string text = log.str();
  INFO(text);
  const std::size_t at = text.find("time per step ");
  REQUIRE(at != std::string::npos);
  const std::string line = text.substr(at, text.find('\n', at) - at);
  // Every phase of the step loop is listed once; a bonded crush spends time in both force kernels.
  double sum = 0;
  for (const char* phase : {"contacts", "bonds", "integration", "neighbour search", "output", "monitor", "other"}) {
    const std::size_t p = line.find(std::string(" ") + phase + " ");
    REQUIRE(p != std::string::npos);
    const double share = std::stod(line.substr(p + std::strlen(phase) + 2));
    CHECK(share >= 0);
    if (std::string(phase) == "contacts" || std::string(phase) == "bonds") CHECK(share > 1);
    sum += share;
  }
  CHECK(sum == Approx(100).margin(0.5));  // each printed to 0.1 %
}
