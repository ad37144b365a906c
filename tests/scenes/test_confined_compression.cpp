// Confined uniaxial compression (the rapeseed paper's test) on a small box of grains, in seconds: the lateral
// pressure ratio lies between 0 and 1; frictional grains (mu = 0.5) transmit less of the vertical
// pressure sideways than frictionless ones; for the frictional packing the ratio is near Jaky's
// 1 - sin(phi), phi measured on the same grains in a direct shear cell (stated tolerance below); unloading
// leaves the lid pressure at zero; the effective modulus is positive.
#include <numbers>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <omp.h>
#include <sstream>

#include "core/io/JsonReader.hpp"
#include "core/run/SceneRunner.hpp"
#include "scenes/SceneTypes.hpp"
#include "tests/TestRuns.hpp"
#include "tests/scenes/ShearCellScene.hpp"

using namespace gp;

namespace {

json scene_json(double mu, int count = 700) {
  json j = {
      {"scene", "confined_compression"},
      {"materials", {{{"name", "grain"}, {"density_kg_m3", 1050}, {"young_Pa", 2e7}, {"poisson", 0.25}},
                     {{"name", "steel"}, {"density_kg_m3", 7800}, {"young_Pa", 2.1e11}, {"poisson", 0.3}}}},
      {"interactions", {{{"materials", {"grain", "grain"}}, {"restitution", 0.4}, {"sliding_friction", mu}},
                        {{"materials", {"grain", "steel"}}, {"restitution", 0.4}, {"sliding_friction", 0.0}}}},
      {"particles", {{"generator", "random_insertion"}, {"count", count}, {"material", "grain"}, {"seed", 3},
                     {"radius_m", {{"distribution", "uniform"}, {"min_m", 0.00045}, {"max_m", 0.0005}}},
                     {"region", {{"type", "box"}, {"min_m", {0.0005, 0.0005, 0.0005}}, {"max_m", {0.0075, 0.0075, 0.04}}}}}},
      {"walls", {{{"name", "box"}, {"type", "box"}, {"material", "steel"}, {"min_m", {0, 0, 0}}, {"max_m", {0.008, 0.008, 0.041}}}}},
      {"time_step", {{"fraction_of_critical", 0.5}}},
      {"confined_compression",
       {{"box_wall", "box"}, {"settle", {{"max_time_s", 0.3}, {"min_time_s", 0.1}, {"speed_m_s", 0.01}}}, {"lid_speed_m_s", 0.05},
        {"reference_pressure_Pa", 2e4}, {"report_pressures_Pa", {1e4, 2e4}}}},
      {"output", {{"series_interval_s", 1e-4}}}};
  return j;
}
std::string scene(double mu) { return scene_json(mu).dump(); }

// The same grains (mu = 0.5) in a Jenike direct shear cell at 10 kPa: their friction angle.
std::string shear_scene() { return test::shear_cell_scene(0.5, 0.0005).dump(); }

std::map<std::string, double> run_text(const std::string& text, const std::string& name, std::vector<std::vector<double>>* rows = nullptr) {
  omp_set_num_threads(1);  // 700-900 grains: one thread is faster than two
  const SceneSpec spec = read_scene_text(text, name + ".json");
  BuiltScene b = build_scene(spec, make_scene_controller(spec));
  RunOptions opt;
  opt.out_dir = (std::filesystem::temp_directory_path() / ("gp_confined_" + name)).string();
  opt.quiet = true;
  std::ostringstream log;
  const RunOutcome r = run_scene(spec, b, opt, log);
  INFO(log.str());
  REQUIRE(r.exit_code == 0);
  if (rows) *rows = r.rows;
  return r.summary;
}

std::map<std::string, double> run(double mu, std::vector<std::vector<double>>* rows = nullptr) {
  return run_text(scene(mu), "mu" + std::to_string(int(mu * 10)), rows);
}

}  // namespace

TEST_CASE("Confined compression: pressure ratio between 0 and 1, lower with friction, near 1 - sin(phi)",
          "[scene][confined]") {
  std::vector<std::vector<double>> rows;
  const auto smooth = run(0.0), rough = run(0.5, &rows);
  const double k0 = smooth.at("pressure_ratio_at_10kPa"), k5 = rough.at("pressure_ratio_at_10kPa");
  INFO("sigma_l / sigma_z at 10 kPa: mu = 0: " << k0 << ", mu = 0.5: " << k5 << "; kL (tangent) " << smooth.at("kL_at_10kPa")
                                               << ", " << rough.at("kL_at_10kPa"));
  WARN("confined compression: pressure ratio at 10 kPa, mu = 0: " << k0 << ", mu = 0.5: " << k5);
  CHECK(k0 > 0);
  CHECK(k0 < 1);
  CHECK(k5 > 0);
  CHECK(k5 < k0 - 0.1);
  // Jaky: K0 = 1 - sin(phi), with phi the peak friction angle of the same grains sheared at the
  // same stress in a direct shear cell.
  const auto shear = run_text(shear_scene(), "shear");
  const double phi = std::atan(shear.at("peak_shear_stress_Pa") / shear.at("normal_stress_Pa"));
  const double jaky = 1 - std::sin(phi);
  WARN("confined compression: phi " << phi * 180 / std::numbers::pi << " deg, Jaky " << jaky << ", K0 " << k5);
  // Measured: phi = 37.0 deg, 1 - sin(phi) = 0.398, K0 = 0.474 (0.076 above; Jaky's rule is an
  // empirical one for soils, and loose-poured spheres sit above it). Allowed: 0.25 either side, and
  // K0 within 0.35-0.70 (K0 = 0.50-0.63 for the 22-30 degrees of dense packings, Thornton 2000).
  CHECK(k5 == Approx(jaky).margin(0.25));
  CHECK(k5 > 0.35);
  CHECK(k5 < 0.70);
  CHECK(rough.at("effective_modulus_at_10kPa_Pa") > 0);
  CHECK(rough.at("max_vertical_pressure_Pa") >= 2e4);
  // Unloaded: the lid is back where loading began and carries (almost) nothing.
  const auto& last = rows.back();
  CHECK(last[4] < 0.02 * 2e4);
}

TEST_CASE("Confined compression with a frictionless fill: denser than a frictional one, and resumed bit for bit after loading began",
          "[scene][confined][settle][checkpoint]") {
  // 300 grains of mu = 0.5: poured with their friction, and poured frictionless (settle.friction 0)
  // with mu = 0.5 switched on for the test.
  json fill = scene_json(0.5, 300);
  fill["confined_compression"]["settle"]["friction"] = 0.0;
  std::vector<std::vector<double>> rows;
  const auto rough = run_text(scene_json(0.5, 300).dump(), "rough_fill");
  const auto smooth_fill = run_text(fill.dump(), "smooth_fill", &rows);
  INFO("porosity when loading starts: frictional fill " << rough.at("initial_porosity") << ", frictionless fill "
                                                       << smooth_fill.at("initial_porosity"));
  CHECK(smooth_fill.at("initial_porosity") < rough.at("initial_porosity") - 0.02);
  // Friction is back for the test: the frictionless fill's ratio is that of frictional grains
  // (the first test: 0.80 for frictionless grains, 0.47 for mu = 0.5).
  CHECK(smooth_fill.at("pressure_ratio_at_10kPa") < 0.65);

  // Stopped half-way between the start of loading (phase 1) and the end, and resumed: the friction
  // must be the grains' own after the resume, not the fill's, for the series to match bit for bit.
  RunOutcome whole;
  whole.rows = rows;
  whole.summary = smooth_fill;
  test::check_resumes_bit_for_bit(read_scene_text(fill.dump(), "smooth_fill.json"), whole, 1,
                                  (std::filesystem::temp_directory_path() / "gp_confined_smooth_parts").string(), scene_types());
}
