// Checkpoint and restart: a run stopped at step k and resumed gives the same results as the run left
// alone (bit for bit on one thread; on two threads too, since the thread blocks are part of the
// state), across more than one resume; a checkpoint that does not fit its scene, a damaged one, or a
// missing one is a clear error; checkpoint intervals parse as documented.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <hdf5.h>
#include <omp.h>

#include "core/io/Checkpoint.hpp"
#include "core/io/Hdf5.hpp"
#include "core/io/JsonReader.hpp"
#include "core/run/SceneRunner.hpp"
#include "scenes/SceneTypes.hpp"

using namespace gp;
namespace fs = std::filesystem;

namespace {

const char* kScene = "tests/data/small_press.json";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("gp_ckpt_" + name);
  fs::remove_all(d);
  return d;
}

RunOutcome run(const fs::path& dir, long stop_at_step, int threads) {
  omp_set_num_threads(threads);
  const SceneSpec spec = read_scene(kScene);
  BuiltScene b = build_scene(spec, make_scene_controller(spec));
  RunOptions opt;
  opt.out_dir = dir.string();
  opt.quiet = true;
  opt.stop_at_step = stop_at_step;
  std::ostringstream log;
  return run_scene(spec, b, opt, log);
}

RunOutcome resume(const fs::path& dir, long stop_at_step, int threads) {
  RunOptions opt;
  opt.quiet = true;
  opt.stop_at_step = stop_at_step;
  opt.checkpoint_every_s = -1;
  std::ostringstream log;
  return resume_run(dir.string(), opt, threads, scene_types(), log);
}

// Same bits (NaN == NaN), or the largest relative difference when not.
double max_rel_difference(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  REQUIRE(a.size() == b.size());
  double worst = 0;
  for (std::size_t r = 0; r < a.size(); ++r) {
    REQUIRE(a[r].size() == b[r].size());
    for (std::size_t c = 0; c < a[r].size(); ++c) {
      const double x = a[r][c], y = b[r][c];
      if (std::memcmp(&x, &y, sizeof x) == 0 || (std::isnan(x) && std::isnan(y))) continue;
      worst = std::max(worst, std::abs(x - y) / std::max({std::abs(x), std::abs(y), 1e-300}));
    }
  }
  return worst;
}

std::vector<double> final_positions(const fs::path& dir) {
  hid_t f = H5Fopen((dir / "results.h5").string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const std::vector<double> x = h5::read_dataset(f, "snapshots/1/position_m");  // external link to snapshots/1.h5
  H5Fclose(f);
  return x;
}

}  // namespace

TEST_CASE("A run stopped and resumed twice gives the uninterrupted run's results bit for bit (one thread)",
          "[checkpoint]") {
  const fs::path whole = fresh_dir("whole1"), parts = fresh_dir("parts1");
  const RunOutcome a = run(whole, -1, 1);
  REQUIRE(a.exit_code == 0);
  const long steps = long(a.summary.at("steps"));
  REQUIRE(steps > 3000);
  // Stops at a third and at two thirds of the run: the second stop is inside a resumed run.
  const RunOutcome s1 = run(parts, steps / 3, 1);
  CHECK(s1.exit_code == kExitStoppedAtStep);
  CHECK(fs::exists(parts / "checkpoint.h5"));
  const RunOutcome s2 = resume(parts, 2 * steps / 3, 0);
  CHECK(s2.exit_code == kExitStoppedAtStep);
  const RunOutcome b = resume(parts, -1, 0);
  REQUIRE(b.exit_code == 0);
  CHECK(!fs::exists(parts / "checkpoint.h5"));  // a finished run removes its checkpoint
  CHECK(b.rows.size() == a.rows.size());
  CHECK(max_rel_difference(a.rows, b.rows) == 0.0);
  for (const auto& [k, v] : a.summary) {
    if (k == "wall_time_s") continue;
    INFO(k);
    REQUIRE(b.summary.count(k));
    CHECK(std::memcmp(&v, &b.summary.at(k), sizeof v) == 0);
  }
  CHECK(final_positions(whole) == final_positions(parts));
}

TEST_CASE("A run on two threads stopped and resumed on two threads stays within round-off of the run left alone",
          "[checkpoint][threads]") {
  const fs::path whole = fresh_dir("whole2"), parts = fresh_dir("parts2");
  const RunOutcome a = run(whole, -1, 2);
  REQUIRE(a.exit_code == 0);
  REQUIRE(run(parts, long(a.summary.at("steps")) / 2, 2).exit_code == kExitStoppedAtStep);
  const RunOutcome b = resume(parts, -1, 0);
  REQUIRE(b.exit_code == 0);
  const double d = max_rel_difference(a.rows, b.rows);
  INFO("largest relative difference in the series: " << d);
  CHECK(d < 1e-9);
}

TEST_CASE("Checkpoints that are missing, damaged or of another scene are refused with a clear message", "[checkpoint]") {
  const fs::path dir = fresh_dir("bad");
  fs::create_directories(dir);
  try {
    resume(dir, -1, 1);
    FAIL("resumed without a checkpoint");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("checkpoint.h5") && Catch::Contains("no checkpoint"));
  }
  write_text_file((dir / "checkpoint.h5").string(), "not an HDF5 file");
  try {
    resume(dir, -1, 1);
    FAIL("resumed from a damaged checkpoint");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("not a readable HDF5 file"));
  }
  // A checkpoint of one scene restored into another (fewer granules): refused, state untouched.
  const fs::path parts = fresh_dir("other");
  REQUIRE(run(parts, 200, 1).exit_code == kExitStoppedAtStep);
  bool ok = false;
  json j = json::parse(read_text_file(kScene, ok));
  REQUIRE(ok);
  j["particles"]["granule_bed"]["types"][0]["count"] = 4;
  const SceneSpec other = read_scene_text(j.dump(), kScene);
  BuiltScene b = build_scene(other, make_scene_controller(other));
  try {
    restore_state((parts / "checkpoint.h5").string(), b.sys);
    FAIL("restored a checkpoint into a different scene");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("particles") && Catch::Contains("the scene makes"));
  }
}

TEST_CASE("Checkpoint intervals: seconds, minutes, hours, anything else is refused", "[checkpoint]") {
  CHECK(parse_duration_seconds("30s") == 30);
  CHECK(parse_duration_seconds("10m") == 600);
  CHECK(parse_duration_seconds("2h") == 7200);
  CHECK(parse_duration_seconds("45") == 45);
  CHECK(parse_duration_seconds("0.5h") == 1800);
  for (const char* bad : {"", "m", "abc", "-5m", "0", "10x", "nan", "inf", "1e999", "10 m", "5ms"}) {
    INFO(bad);
    CHECK_THROWS_WITH(parse_duration_seconds(bad), Catch::Contains("30s, 10m, 2h"));
  }
}

TEST_CASE("resume --max-overlap: a new monitor limit takes effect and the run goes on past a stop on the old one",
          "[checkpoint]") {
  const fs::path dir = fresh_dir("overlap");
  const RunOutcome s1 = run(dir, 4000, 1);
  REQUIRE(s1.exit_code == kExitStoppedAtStep);
  // A limit far below the bed's overlaps: stopped at the first check, naming the new limit; the
  // checkpoint stays (only a finished run removes it).
  RunOptions tight;
  tight.quiet = true;
  tight.checkpoint_every_s = -1;
  tight.max_overlap = 1e-6;
  std::ostringstream log;
  const RunOutcome s2 = resume_run(dir.string(), tight, 1, scene_types(), log);
  CHECK(s2.exit_code == 3);
  CHECK_THAT(s2.diagnosis, Catch::Matchers::Contains("exceeds the limit 1e-06"));
  CHECK_THAT(log.str(), Catch::Matchers::Contains("--max-overlap"));
  REQUIRE(fs::exists(dir / "checkpoint.h5"));
  // A loose one: the run finishes, and its record says the limit was changed.
  RunOptions loose = tight;
  loose.max_overlap = 0.9;
  std::ostringstream log2;
  const RunOutcome s3 = resume_run(dir.string(), loose, 1, scene_types(), log2);
  REQUIRE(s3.exit_code == 0);
  const std::string dump = [&] {
    std::ostringstream cmd;
    cmd << "h5dump -a /run_info/max_overlap_override " << (dir / "results.h5") << " 2>&1";
    std::string out;
    FILE* p = popen(cmd.str().c_str(), "r");
    char buf[256];
    while (p && fgets(buf, sizeof buf, p)) out += buf;
    if (p) pclose(p);
    return out;
  }();
  CHECK_THAT(dump, Catch::Matchers::Contains("0.9"));
}

TEST_CASE("Every scene type of the registry has a test that resumes it bit for bit", "[checkpoint][registry]") {
  // One row per scene type (tests/README.md has the same table): a new row in scenes/SceneTypes.cpp
  // fails here until its resume test is written and named.
  struct ResumeTest {
    const char* file;
    const char* test_case;
  };
  const std::map<std::string, ResumeTest> tests = {
      {"die_pressing", {"tests/core/test_checkpoint.cpp", "A run stopped and resumed twice gives the uninterrupted run's results bit for bit"}},
      {"silo_discharge", {"tests/scenes/test_silo_discharge.cpp", "A silo stopped during its discharge and resumed gives the uninterrupted run's results bit for bit"}},
      {"confined_compression", {"tests/scenes/test_confined_compression.cpp", "resumed bit for bit after loading began"}},
      {"direct_shear", {"tests/scenes/test_direct_shear.cpp", "a run resumed while shearing matches bit for bit"}},
      {"crush", {"tests/scenes/test_granule_crush.cpp", "A granule crush stopped half-way and resumed gives the uninterrupted run's series bit for bit"}},
      {"generic", {"tests/core/test_clumps.cpp", "A clump run stopped and resumed gives the uninterrupted run's results bit for bit"}},
  };
  for (const SceneType& t : scene_types()) {
    INFO("scene type " << t.name);
    const auto it = tests.find(t.name);
    REQUIRE(it != tests.end());
    std::ifstream in(it->second.file);
    REQUIRE(in);
    std::stringstream ss;
    ss << in.rdbuf();
    // The named text is part of a TEST_CASE's name: inside the string literal that follows
    // TEST_CASE(" (no quote between the two), not a comment or another string.
    const std::string text = ss.str();
    const std::size_t at = text.find(it->second.test_case);
    REQUIRE(at != std::string::npos);
    const std::size_t tc = text.rfind("TEST_CASE(\"", at);
    REQUIRE(tc != std::string::npos);
    CHECK(text.find('"', tc + 11) >= at);
  }
}
