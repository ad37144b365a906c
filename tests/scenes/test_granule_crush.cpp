// The crush scene type (one bonded granule between two plates): a run stopped half-way through the
// crush, after bonds have begun to break, and resumed gives the uninterrupted run's series bit for
// bit (the bonds' yield and fracture state, the contacts' history and the plates' motion all come
// back from the checkpoint).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <omp.h>

#include "core/io/JsonReader.hpp"
#include "core/run/SceneRunner.hpp"
#include "scenes/SceneTypes.hpp"
#include "tests/TestRuns.hpp"

using namespace gp;

TEST_CASE("A granule crush stopped half-way and resumed gives the uninterrupted run's series bit for bit",
          "[scene][crush][checkpoint]") {
  omp_set_num_threads(1);
  std::ifstream in("scenes/granule/crush.json");
  REQUIRE(in);
  json j = json::parse(in);
  // The shipped porcelain granule coarse-grained to 60 primaries, crushed by 50 um: about 25,000
  // steps, with bonds breaking in the second half.
  j["particles"]["granule"]["target_count"] = 60;
  j["crush"]["max_displacement_m"] = 5e-5;
  j["output"] = {{"series_interval_s", 2e-6}};
  // Includes are resolved relative to the file, so the text keeps the shipped scene's folder.
  const SceneSpec spec = read_scene_text(j.dump(), "scenes/granule/crush_small.json");
  BuiltScene b = build_scene(spec, make_scene_controller(spec));
  const RunOutcome whole = test::run_quietly(spec, b, (std::filesystem::temp_directory_path() / "gp_crush_whole").string());
  REQUIRE(whole.summary.at("bonds_broken") > 0);
  test::check_resumes_bit_for_bit(spec, whole, -1, (std::filesystem::temp_directory_path() / "gp_crush_parts").string(),
                                  scene_types());
}
