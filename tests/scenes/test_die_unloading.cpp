// The die-pressing protocol of the experiment (press to a stress, hold, withdraw, relax, measure the
// green body after unloading) and the poured fill of a granule bed.
#include <numbers>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/io/JsonReader.hpp"
#include "core/run/SceneRunner.hpp"
#include "scenes/SceneTypes.hpp"
#include "tests/SphereInDie.hpp"
#include "tests/TestRuns.hpp"

using namespace gp;
using gp::test::run_quietly;

namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

TEST_CASE("After unloading, one elastic sphere pressed in the die springs back by its two Hertz overlaps",
          "[scene][die_pressing][unloading]") {
  // A glass sphere (R 0.5 mm) on the steel floor of a 2 mm die, pressed by the punch to 3.18 MPa
  // (10 N), held, withdrawn and left to relax. Under load the compact is 2R - 2 delta high, with
  // Hertz's delta = (3 F / (4 E* sqrt(R)))^(2/3) at the floor and at the punch; unloaded it is 2R
  // again (less the overlap under its own weight, 1e-4 of delta).
  const double R = 5e-4, Rd = 1e-3, F = 10.0;
  json scene = test::sphere_in_die(R, Rd, 5.0);
  const json pressing{{"punch_speed_m_s", 0.005}, {"target_stress_Pa", F / (kPi * Rd * Rd)}, {"hold_s", 2e-4}, {"withdraw", true},
                           {"relax_s", 2e-4}, {"report", {{"stress_Pa", 1e6}}}};
  for (const auto& [k, v] : pressing.items()) scene["die_pressing"][k] = v;
  json with_experiment = scene;
  // The measured laws to print beside the run (the porcelain paper's Table 3, as data/ gives them).
  with_experiment["die_pressing"]["experiment"] = {{"pressure_Pa", 25e6},
                                                   {"green_density", {{"unit", "g/cm3"}, {"a", 1.692}, {"b", 0.02107}}},
                                                   {"porosity", {{"unit", "%"}, {"a", 39.11}, {"b", -0.06025}}}};
  const auto dir = std::filesystem::temp_directory_path() / "gp_die_unloading";
  std::filesystem::create_directories(dir);
  const SceneSpec spec = read_scene_text(with_experiment.dump(), (dir / "sphere.json").string());
  BuiltScene b = build_scene(spec, make_scene_controller(spec));
  const RunOutcome r = run_quietly(spec, b, (dir / "out").string());
  auto& v = r.summary;
  REQUIRE(v.count("compact_height_after_unloading_m"));
  REQUIRE(v.count("spring_back"));
  // The force the punch stopped at (the force stage ends on the step it is first reached).
  const double f = v.at("max_stress_Pa") * kPi * Rd * Rd;
  CHECK(f == Approx(F).epsilon(0.02));
  const double es = 1.0 / ((1 - 0.22 * 0.22) / 6.3e10 + (1 - 0.3 * 0.3) / 2.1e11);
  const double delta = std::pow(3 * f / (4 * es * std::sqrt(R)), 2.0 / 3.0);
  const double expected = 2 * R / (2 * R - 2 * delta) - 1;
  INFO("Hertz overlap " << delta << " m; spring-back " << v.at("spring_back") << ", expected " << expected);
  CHECK(v.at("compact_height_after_unloading_m") == Approx(2 * R).epsilon(1e-5));
  CHECK(v.at("spring_back") == Approx(expected).epsilon(0.002));
  const double m = 2500 * 4.0 / 3.0 * kPi * R * R * R * (1 + 5.0 / 95.0);  // with its water (5 wt.%)
  CHECK(v.at("green_density_wet_after_unloading_kg_m3") == Approx(m / (kPi * Rd * Rd * 2 * R)).epsilon(1e-5));
  CHECK(v.at("porosity_after_unloading") == Approx(1 - (4.0 / 3.0 * R * R * R) / (Rd * Rd * 2 * R)).epsilon(1e-5));
  // Lifted slowly, the punch carried load until the sphere had its full height back: the whole
  // spring-back was quasi-static.
  REQUIRE(v.count("spring_back_at_release"));
  CHECK(v.at("spring_back_at_release") == Approx(expected).epsilon(0.01));
  // Under load the density was higher than after unloading: the punch left a springing compact.
  CHECK(v.at("green_density_wet_after_unloading_kg_m3") < m / (kPi * Rd * Rd * (2 * R - 2 * delta)));
  // The loading curve ends on the step the press stopped: its last press row carries the target
  // stress (the series' regular rows straddle it), so a reading at the target stress finds it.
  const auto col = [&](const std::string& name) {
    const auto it = std::find(r.columns.begin(), r.columns.end(), name);
    REQUIRE(it != r.columns.end());
    return std::size_t(it - r.columns.begin());
  };
  const std::size_t cp = col("phase"), cs = col("stress_Pa"), ct = col("time_s");
  double last_press = 0, gap = 0;
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    if (r.rows[k][cp] == 1) last_press = r.rows[k][cs];
    if (k > 0) gap = std::max(gap, r.rows[k][ct] - r.rows[k - 1][ct]);
  }
  CHECK(last_press >= F / (kPi * Rd * Rd));
  CHECK(last_press == v.at("max_stress_Pa"));
  CHECK(gap <= 1.0001 * spec.series_interval + 2 * r.summary.at("time_step_s"));  // the regular rows keep their spacing
  // Beside the experiment: the laws at 5 wt.%, and mass conservation's bound with every pore full of
  // water: (solid + water mass) / (solid + water volume) for 1 kg of glass and its 5/95 kg of water.
  CHECK(v.at("experiment_green_density_wet_kg_m3") == Approx(1692 * std::exp(0.02107 * 5)).epsilon(1e-12));
  CHECK(v.at("experiment_porosity") == Approx(0.3911 * std::exp(-0.06025 * 5)).epsilon(1e-12));
  const double water = 5.0 / 95.0;
  CHECK(v.at("no_air_green_density_wet_kg_m3") == Approx((1 + water) / (1 / 2500.0 + water / 1000.0)).epsilon(1e-9));
}

TEST_CASE("Lifted faster than it can follow, the punch lets go at once and the sphere flies off with its floor contact's elastic energy",
          "[scene][die_pressing][unloading]") {
  // The sphere of the test above, perfectly elastic (restitution 1), pressed to 10 N and the punch
  // lifted at 100 m/s, far faster than the sphere recovers (its overlap of about 3.6 um comes back in
  // some 1e-6 s at the few m/s it reaches). The punch's contact is gone within a few steps; the
  // floor's then gives the sphere its stored Hertz energy, (2/5) F delta (Hertz's force integrated
  // over the overlap), and it leaves the floor with that as kinetic energy. The summary must say the
  // spring-back came after the punch let go.
  const double R = 5e-4, Rd = 1e-3, F = 10.0;
  json scene = test::sphere_in_die(R, Rd, 5.0);
  for (auto& ia : scene["interactions"]) ia["restitution"] = 1.0;
  const json pressing{{"punch_speed_m_s", 0.005}, {"target_stress_Pa", F / (kPi * Rd * Rd)}, {"hold_s", 2e-5}, {"withdraw", true},
                      {"withdraw_speed_m_s", 100.0}, {"withdraw_m", 1e-3}, {"relax_s", 4e-5}, {"report", {{"stress_Pa", 1e6}}}};
  for (const auto& [k, v] : pressing.items()) scene["die_pressing"][k] = v;
  const auto dir = std::filesystem::temp_directory_path() / "gp_die_fast_lift";
  std::filesystem::create_directories(dir);
  const SceneSpec spec = read_scene_text(scene.dump(), (dir / "sphere.json").string());
  BuiltScene b = build_scene(spec, make_scene_controller(spec));
  const RunOutcome r = run_quietly(spec, b, (dir / "out").string());
  const auto& v = r.summary;
  const double f = v.at("max_stress_Pa") * kPi * Rd * Rd;
  const double es = 1.0 / ((1 - 0.22 * 0.22) / 6.3e10 + (1 - 0.3 * 0.3) / 2.1e11);
  const double delta = std::pow(3 * f / (4 * es * std::sqrt(R)), 2.0 / 3.0);
  const System& s = b.sys;
  const double m = s.p.m[0] / s.mass_scale;
  const double kinetic = 0.5 * m * norm2(s.p.v[0]);
  INFO("peak force " << f << " N, Hertz overlap " << delta << " m; kinetic energy " << kinetic << " J, (2/5) F delta "
                     << 0.4 * f * delta << " J; spring-back " << v.at("spring_back"));
  CHECK(kinetic == Approx(0.4 * f * delta).epsilon(0.02));
  CHECK(s.p.v[0].z > 0);
  // Let go at once: at most a tenth of the overlaps came back while the punch still touched.
  REQUIRE(v.count("spring_back_at_release"));
  CHECK(v.at("spring_back_at_release") < 0.1 * 2 * delta / (2 * R));
  CHECK(v.at("spring_back") > 0.1);  // the sphere is in flight, far above its own height
}

TEST_CASE("A poured granule bed holds the fill mass, rests denser than the dropped one, and no granules overlap",
          "[scene][granule_bed][pour]") {
  // Granules of 12 primaries (0.2 mm) in a 1.2 mm die, as many as make 0.4 mg (about 65, three layers).
  const auto granule_bed = [](const std::string& method) {
    json j = {
        {"scene", "die_pressing"},
        {"materials", {{{"name", "clay"}, {"density_kg_m3", 2600}, {"young_Pa", 1e9}, {"poisson", 0.2}},
                       {{"name", "steel"}, {"density_kg_m3", 7800}, {"young_Pa", 2.1e11}, {"poisson", 0.3}}}},
        {"interactions", {{{"materials", {"clay", "clay"}}, {"restitution", 0.5}, {"sliding_friction", 0.5}},
                          {{"materials", {"clay", "steel"}}, {"restitution", 0.5}, {"sliding_friction", 0.3}}}},
        {"particles",
         {{"granule_bed",
           {{"types", {{{"count", 1},
                        {"granule", {{"diameter_m", 2e-4}, {"porosity", 0.45}, {"target_count", 12}, {"seed", 3},
                                     {"components", {{{"material", "clay"}, {"mass_fraction", 100}, {"d10_m", 4e-5}, {"d50_m", 5e-5}, {"d90_m", 6e-5}}}}}}}}},
            {"candidates", 4}, {"seed", 2}, {"fill_mass_kg", 4e-7}, {"fill", {{"method", method}}}}}}},
        {"walls",
         {{{"name", "die"}, {"type", "cylinder"}, {"material", "steel"}, {"point_m", {0, 0, 0}}, {"axis", {0, 0, 1}}, {"radius_m", 6e-4}},
          {{"name", "floor"}, {"type", "plane"}, {"material", "steel"}, {"point_m", {0, 0, 0}}, {"normal", {0, 0, 1}}},
          {{"name", "punch"}, {"type", "disc"}, {"material", "steel"}, {"point_m", {0, 0, 0}}, {"normal", {0, 0, -1}}, {"radius_m", 6e-4}}}},
        {"die_pressing",
         {{"die_wall", "die"}, {"punch_wall", "punch"}, {"floor_wall", "floor"}, {"settle", {{"max_time_s", 0}}},
          {"punch_speed_m_s", 0.1}, {"target_strain", 0.1}}},
        {"time_step", {{"fraction_of_critical", 0.3}}}};
    return j;
  };
  const auto build = [&](const std::string& method) {
    const SceneSpec spec = read_scene_text(granule_bed(method).dump(), "bed.json");
    return build_scene(spec, make_scene_controller(spec));
  };
  BuiltScene dropped = build("drop"), poured = build("pour");
  const System& s = poured.sys;
  // The fill mass: the granule count is the fill mass over one granule's mass, rounded.
  double mass = 0;
  for (std::size_t i = 0; i < s.p.size(); ++i) mass += 2600 * 4.0 / 3.0 * kPi * std::pow(s.p.r[i], 3);
  const double per_granule = mass / double(poured.granules.size());
  CHECK(std::abs(double(poured.granules.size()) - 4e-7 / per_granule) <= 0.5);
  CHECK(poured.granules.size() == dropped.granules.size());
  // No primary of one granule overlaps one of another, nor the die or floor.
  std::vector<int> owner(s.p.size(), -1);
  for (std::size_t g = 0; g < poured.granules.size(); ++g)
    for (std::size_t k = 0; k < poured.granules[g].count; ++k) owner[poured.granules[g].first + k] = int(g);
  double worst = 1e300, top_poured = 0, top_dropped = 0;
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    REQUIRE(owner[i] >= 0);
    worst = std::min(worst, s.p.x[i].z - s.p.r[i]);
    worst = std::min(worst, 6e-4 - std::hypot(s.p.x[i].x, s.p.x[i].y) - s.p.r[i]);
    for (std::size_t j = i + 1; j < s.p.size(); ++j)
      if (owner[j] != owner[i]) worst = std::min(worst, norm(s.p.x[j] - s.p.x[i]) - s.p.r[i] - s.p.r[j]);
    top_poured = std::max(top_poured, s.p.x[i].z + s.p.r[i]);
  }
  for (std::size_t i = 0; i < dropped.sys.p.size(); ++i) top_dropped = std::max(top_dropped, dropped.sys.p.x[i].z + dropped.sys.p.r[i]);
  INFO("smallest gap " << worst << " m; bed top poured " << top_poured << " m, dropped " << top_dropped << " m");
  CHECK(worst >= 0);
  // Poured to rest, the same granules stand lower than dropped straight down (where each rests on
  // the first it meets).
  CHECK(top_poured < 0.95 * top_dropped);
}
