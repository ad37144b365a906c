// Calibration (core/Calibration): the objective is the RMS relative stress error in the window;
// identifiability: a curve made by granupress itself at a known bond yield strength is calibrated
// from another start and the known value comes back; an interrupted calibration resumes from its
// log without rerunning what was done; bad calibration files are refused naming file and field.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "core/study/Calibration.hpp"
#include "core/io/JsonReader.hpp"
#include "core/run/SceneSpec.hpp"
#include "scenes/SceneTypes.hpp"
#include "core/study/Sweep.hpp"
#include "tests/Skip.hpp"

using namespace gp;
using Catch::Matchers::Contains;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int sh(const std::string& cmd) { return WEXITSTATUS(std::system(cmd.c_str())); }

// The message a calibration file is refused with ("" when it is accepted: the caller's checks fail).
std::string refusal_of(const std::string& path) {
  try {
    read_calibration(path);
  } catch (const SceneError& e) {
    return e.what();
  }
  FAIL("no error for " << path);
  return "";
}

}  // namespace

TEST_CASE("Calibration objective: zero on the measured curve, the relative error when scaled, 1 where not reached",
          "[calibration]") {
  MeasuredCurve m;
  for (int k = 0; k <= 20; ++k) {
    m.strain.push_back(0.02 * k);
    m.stress_Pa.push_back(1e5 + 1e7 * (0.02 * k) * (0.02 * k));
  }
  double w = 0;
  CHECK(curve_objective(m.strain, m.stress_Pa, m, 0.15, 0.35, w) == Approx(0).margin(1e-20));
  CHECK(w == 10);  // strains 0.16 ... 0.34
  std::vector<double> scaled = m.stress_Pa;
  for (double& s : scaled) s *= 1.1;
  w = 0;
  const double sum = curve_objective(m.strain, scaled, m, 0.15, 0.35, w);
  CHECK(std::sqrt(sum / w) == Approx(0.1).epsilon(1e-12));
  // A simulation that stopped at 25 % strain: the 5 points beyond count as error 1 each.
  std::vector<double> e_short(m.strain.begin(), m.strain.begin() + 13), s_short(m.stress_Pa.begin(), m.stress_Pa.begin() + 13);
  w = 0;
  CHECK(curve_objective(e_short, s_short, m, 0.15, 0.35, w) == Approx(5).epsilon(1e-12));
}

TEST_CASE("Calibration: bad files are refused naming the file, the field and the allowed range", "[calibration]") {
  const std::string dir = "/tmp/gp_test_calib_bad";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir + "/curve.csv");
    f << "strain,stress_Pa\n0.1,1e5\n0.2,2e5\n0.3,3e5\n";
  }
  const std::string base = std::filesystem::absolute("scenes/porcelain/calibration_base.json").string();
  {
    std::ofstream f(dir + "/bad.json");
    f << R"({"base_scene": ")" << base << R"(",
      "parameters": [{"path": "/bond_materials/0/no_such/x", "min": 1, "max": 0.5},
                     {"path": "/bond_materials/0/yield_strength_Pa", "min": 0, "max": 1e7, "scale": "log"}],
      "curves": [{"file": "curve.csv", "moisture_percent": 150}],
      "window": [0.4, 0.2]})";
  }
  {
    const std::string m = refusal_of(dir + "/bad.json");
    CHECK_THAT(m, Contains(dir + "/bad.json: /parameters/0: min 1 is not below max 0.5"));
    CHECK_THAT(m, Contains("/bond_materials/0/no_such/x"));
    CHECK_THAT(m, Contains("/parameters/1/scale: \"log\" needs min > 0"));
    CHECK_THAT(m, Contains("/curves/0/moisture_percent"));
    CHECK_THAT(m, Contains("/window"));
  }
}

TEST_CASE("Calibration \"set\": fixed changes to the base scene are made before the runs, a bad pointer is refused",
          "[calibration]") {
  const std::string dir = "/tmp/gp_test_calib_set";
  std::filesystem::create_directories(dir);
  const std::string base = std::filesystem::absolute("scenes/porcelain/calibration_base.json").string();
  {
    std::ofstream f(dir + "/set.json");
    f << R"({"base_scene": ")" << base << R"(",
      "set": {"/contact_law/model": "hertz_mindlin_plastic", "/bond_materials/0/bending_yield_Pa": 2e6},
      "parameters": [{"path": "/interactions/0/yield_pressure_Pa", "min": 1e8, "max": 1e10, "scale": "log"}],
      "targets": [{"summary": {"max_stress_Pa": 1e6}}]})";
  }
  const CalibrationSpec c = read_calibration(dir + "/set.json");
  CHECK(c.base["contact_law"]["model"] == "hertz_mindlin_plastic");
  CHECK(c.base["bond_materials"][0]["bending_yield_Pa"] == 2e6);
  CHECK_THAT(c.base_text, Contains("hertz_mindlin_plastic"));  // the runs and the log's identity use it
  {
    std::ofstream f(dir + "/bad_set.json");
    f << R"({"base_scene": ")" << base << R"(", "set": {"/no_such/key/deeper": 1, "not a pointer": 2},
      "parameters": [{"path": "/bond_materials/0/yield_strength_Pa", "min": 1e5, "max": 1e7}],
      "targets": [{"summary": {"max_stress_Pa": 1e6}}]})";
  }
  {
    const std::string m = refusal_of(dir + "/bad_set.json");
    CHECK_THAT(m, Contains(dir + "/bad_set.json: /set: \"/no_such/key/deeper\""));
    CHECK_THAT(m, Contains("\"not a pointer\" is not a JSON pointer"));
  }
  {
    std::ofstream f(dir + "/bad_target_set.json");
    f << R"({"base_scene": ")" << base << R"(",
      "parameters": [{"path": "/bond_materials/0/yield_strength_Pa", "min": 1e5, "max": 1e7}],
      "targets": [{"summary": {"max_stress_Pa": 1e6}, "set": {"/particles/no_such_bed/seed": 2}},
                  {"summary": {"max_stress_Pa": 1e6}, "set": {"/moisture/value_percent": 8}}]})";
  }
  {
    const std::string m = refusal_of(dir + "/bad_target_set.json");
    CHECK_THAT(m, Contains(dir + "/bad_target_set.json: /targets/0/set: \"/particles/no_such_bed/seed\""));
    CHECK_THAT(m, Contains("/targets/1/set: \"/moisture/value_percent\": give the target's moisture as \"moisture_percent\""));
  }
  // The shipped bulk-bed calibration: its base scene as run is a valid scene with the plastic law
  // and the yielding bonds; the bulk-bed sweeps read (each run's scene validated).
  const CalibrationSpec bulk = read_calibration("scenes/porcelain/calibration_bulk_bed.json");
  const SceneSpec sb = read_scene_text(bulk.base_text, "scenes/porcelain/bulk_bed_default.json");
  CHECK(sb.contact_model == "hertz_mindlin_plastic");
  REQUIRE(sb.bond_materials.size() == 1);
  CHECK(sb.bond_materials[0].bending_yield == 2e6);
  REQUIRE(bulk.targets.size() == 3);  // three fills
  CHECK(bulk.targets[0].set.empty());
  REQUIRE(bulk.targets[2].set.size() == 1);
  CHECK(bulk.targets[2].set[0].first == "/particles/granule_bed/seed");
  CHECK(bulk.targets[2].set[0].second == 3);
  const std::pair<const char*, std::size_t> sweeps[] = {{"bulk_bed_bond_yield.json", 2}, {"bulk_bed_plastic_yield.json", 2},
                                                        {"bulk_bed_coarse_graining.json", 2}, {"bulk_bed_diagnostics.json", 2},
                                                        {"bulk_bed_dense_granules.json", 4}};
  for (const auto& [sweep, runs] : sweeps) {
    INFO(sweep);
    CHECK(read_sweep(std::string("scenes/porcelain/") + sweep).runs.size() == runs);
  }
}

TEST_CASE("Calibration recovers a known bond yield strength from a curve of its own, and resumes from its log",
          "[calibration][cli]") {
  const char* bin = std::getenv("GRANUPRESS_BIN");
  REQUIRE(bin != nullptr);
  const std::string dir = "/tmp/gp_test_calib";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // The shipped base scene with granules of 30 primaries instead of 60 (half the cost of each of the
  // ~20 runs; the stress at 30 % strain still halves when the yield strength does, 1.05 -> 0.63 MPa).
  const std::string base = dir + "/base.json";
  {
    json j = json::parse(slurp("scenes/porcelain/calibration_base.json"));
    j["particles"]["granule_bed"]["types"][0]["granule"]["target_count"] = 30;
    std::string text = j.dump(1);
    const std::string rel = "../../data/", abs = std::filesystem::absolute("data").string() + "/";
    for (std::size_t p = text.find(rel); p != std::string::npos; p = text.find(rel, p + abs.size())) text.replace(p, rel.size(), abs);
    std::ofstream(base) << text;
  }

  // The "measured" curve: the base scene at its own yield strength, 2 MPa.
  REQUIRE(sh(std::string(bin) + " run " + base + " --out " + dir + "/truth --threads 1 --quiet > " + dir + "/truth.log 2>&1") == 0);
  {
    std::ifstream in(dir + "/truth/series.csv");
    std::string line;
    std::getline(in, line);
    std::vector<std::string> head;
    std::stringstream hs(line);
    for (std::string c; std::getline(hs, c, ',');) head.push_back(c);
    const auto col = [&](const std::string& n) { return std::size_t(std::find(head.begin(), head.end(), n) - head.begin()); };
    const std::size_t ce = col("strain"), cs = col("stress_Pa"), cp = col("phase");
    REQUIRE(ce < head.size());
    std::ofstream out(dir + "/measured.csv");
    out << "strain,stress_Pa\n";
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
      if (cells.size() != head.size() || cells[cp] != "1") continue;
      if (std::stod(cells[ce]) >= 0.24) out << cells[ce] << "," << cells[cs] << "\n";
    }
  }
  {
    std::ofstream f(dir + "/calib.json");
    f << R"({"base_scene": ")" << base << R"(",
      "parameters": [{"name": "bond yield strength [Pa]", "path": "/bond_materials/0/yield_strength_Pa",
                      "min": 3e5, "max": 1e7, "start": 8e5, "scale": "log"}],
      "curves": [{"file": "measured.csv"}],
      "window": [0.25, 0.35], "max_evaluations": 30, "x_tolerance": 1e-3})";
  }
  const std::string calib = std::string(bin) + " calibrate " + dir + "/calib.json --out " + dir + "/cal --processes 2 --no-plot";
  // Interrupted after 4 evaluations ...
  CHECK(sh(calib + " --max-evaluations 4 > " + dir + "/first.log 2>&1") == 1);
  CHECK_THAT(slurp(dir + "/first.log"), Contains("stopped at the evaluation limit"));
  // ... and resumed: the 4 come from the log, the rest run.
  const int rc = sh(calib + " > " + dir + "/second.log 2>&1");
  const std::string second = slurp(dir + "/second.log");
  INFO(second);
  REQUIRE(rc == 0);
  CHECK_THAT(second, Contains("resuming: 4 evaluations"));
  const auto line_of = [&](int n) {
    const std::size_t p = second.find("[calibrate] evaluation " + std::to_string(n) + ":");
    return p == std::string::npos ? std::string() : second.substr(p, second.find('\n', p) - p);
  };
  for (int n = 1; n <= 4; ++n) CHECK_THAT(line_of(n), Contains("[from the log]"));
  CHECK_THAT(line_of(5), Contains("wall") && !Contains("[from the log]"));
  const json result = json::parse(slurp(dir + "/cal/calibration.json"));
  const double best = result["parameters"][0]["best"].get<double>();
  // Stated tolerance: 5 % (the run is deterministic, so the objective is exactly 0 at 2 MPa; the
  // optimizer stops within x_tolerance of the scaled range, 1e-3 x ln(1e7/3e5) = 0.35 % in x).
  CHECK(best == Approx(2e6).epsilon(0.05));
  CHECK(result["best_objective"].get<double>() < 0.02);
  CHECK(result["parameters"][0].contains("sensitivity"));

  // Under mpirun the evaluations' runs are spread over the ranks and the log is the same.
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) {
    gp::test::skip_test("mpirun not found: the MPI calibration is not tested (the part before it passed)");
  }
  const std::string mpirun = std::string("mpirun ") + (geteuid() == 0 ? "--allow-run-as-root " : "") + "--oversubscribe -np 2 ";
  const std::string two = std::string(bin) + " calibrate " + dir + "/calib.json --no-plot --max-evaluations 3 --out ";
  CHECK(sh(mpirun + two + dir + "/mpi > " + dir + "/mpi.log 2>&1") == 1);
  CHECK(sh(two + dir + "/fork --processes 2 > " + dir + "/fork.log 2>&1") == 1);
  const auto objectives = [](const std::string& log) {
    std::vector<std::string> v;
    std::stringstream ls(log);
    for (std::string line; std::getline(ls, line);)
      if (line.rfind("[calibrate] evaluation", 0) == 0) v.push_back(line.substr(0, line.find("  wall")));
    return v;
  };
  const auto a = objectives(slurp(dir + "/mpi.log")), b = objectives(slurp(dir + "/fork.log"));
  INFO(slurp(dir + "/mpi.log"));
  CHECK(a.size() == 3);
  CHECK(a == b);
  CHECK(std::filesystem::exists(dir + "/mpi/calibration.h5"));
}

TEST_CASE("Calibration against measured summary values: each value's relative error, logged, reported and resumed",
          "[calibration][cli]") {
  // The law: the weighted squared relative errors of the values; a value the run lacks counts 1.
  MeasuredPoint m;
  m.keys = {"a", "b"};
  m.values = {100, 0.4};
  m.weight = 2;
  double w = 0;
  CHECK(target_objective({{"a", 110}, {"b", 0.5}}, m, w) == Approx(2 * (0.1 * 0.1 + 0.25 * 0.25)).epsilon(1e-12));
  CHECK(w == 4);
  w = 0;
  CHECK(target_objective({{"a", 100}}, m, w) == Approx(2 * 1.0).epsilon(1e-12));

  const char* bin = std::getenv("GRANUPRESS_BIN");
  REQUIRE(bin != nullptr);
  const std::string dir = "/tmp/gp_test_calib_targets";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string base = std::filesystem::absolute("scenes/porcelain/calibration_base.json").string();
  auto write_calib = [&](const std::string& file, const std::string& key) {
    std::ofstream f(dir + "/" + file);
    f << R"({"base_scene": ")" << base << R"(",
      "parameters": [{"name": "bond yield strength [Pa]", "path": "/bond_materials/0/yield_strength_Pa",
                      "min": 3e5, "max": 1e7, "start": 8e5, "scale": "log"}],
      "targets": [{"moisture_percent": 1.5, "summary": {")" << key << R"(": 1.5e6, "packing_fraction_at_max_stress": 0.25}},
                  {"moisture_percent": 1.5, "set": {"/particles/granule_bed/seed": 2},
                   "summary": {")" << key << R"(": 1.5e6, "packing_fraction_at_max_stress": 0.25}}]})";
  };
  write_calib("calib.json", "max_stress_Pa");
  const std::string calib = std::string(bin) + " calibrate " + dir + "/calib.json --out " + dir + "/cal --processes 2 --no-plot";
  CHECK(sh(calib + " --max-evaluations 2 > " + dir + "/first.log 2>&1") == 1);
  const int rc = sh(calib + " --max-evaluations 3 > " + dir + "/second.log 2>&1");
  const std::string second = slurp(dir + "/second.log");
  INFO(second);
  CHECK(rc == 1);  // stopped at the evaluation limit
  CHECK_THAT(second, Contains("resuming: 2 evaluations"));
  CHECK_THAT(second, Contains("2 measured summary points"));
  CHECK_THAT(second, Contains("target 1 (w = 1.5 %, /particles/granule_bed/seed = 2)"));
  const json result = json::parse(slurp(dir + "/cal/calibration.json"));
  REQUIRE(result["targets"].size() == 2);
  const json& t = result["targets"][0];
  const json& t2 = result["targets"][1];
  CHECK(t["moisture_percent"].get<double>() == 1.5);
  CHECK(!t.contains("set"));
  CHECK(t2["set"]["/particles/granule_bed/seed"] == 2);
  // The best objective is the RMS of the best runs' four relative errors, as the runs printed them.
  double sq = 0;
  for (const json* tt : {&t, &t2}) {
    const double s1 = (*tt)["simulated"]["max_stress_Pa"].get<double>(), s2 = (*tt)["simulated"]["packing_fraction_at_max_stress"].get<double>();
    CHECK(s1 > 0);
    CHECK(s2 > 0);
    const double r1 = (s1 - 1.5e6) / 1.5e6, r2 = (s2 - 0.25) / 0.25;
    sq += r1 * r1 + r2 * r2;
  }
  CHECK(result["best_objective"].get<double>() == Approx(std::sqrt(sq / 4)).epsilon(1e-9));
  // The second target's run is another fill: its packing differs from the first's.
  CHECK(t2["simulated"]["packing_fraction_at_max_stress"].get<double>() != t["simulated"]["packing_fraction_at_max_stress"].get<double>());
  CHECK(result["history_objective"].size() == 3);

  // A key that the run's summary does not have stops the calibration after its first run, naming it.
  write_calib("typo.json", "max_stres_Pa");
  const int rc_typo = sh(std::string(bin) + " calibrate " + dir + "/typo.json --out " + dir + "/typo --processes 1 --no-plot > " +
                         dir + "/typo.log 2>&1");
  const std::string typo = slurp(dir + "/typo.log");
  INFO(typo);
  CHECK(rc_typo == 2);
  CHECK_THAT(typo, Contains("typo.json: /targets/0/summary/max_stres_Pa: the run's summary has no such key"));
  CHECK_THAT(typo, Contains("max_stress_Pa"));
}
