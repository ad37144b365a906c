// The undrained pore water of die pressing (models/PoreWater.hpp): Terzaghi's total stress is the
// grains' stress plus the pore pressure, and the pore pressure is the water's bulk modulus times its
// volumetric compression once the pores hold less than the water. Tested against a sphere pressed
// in a die whose pores fill part-way through the Hertz compression: the stop, the split of the punch
// force between contact and water, and the volume balance follow from Hertz's law and K_w alone.
#include <numbers>
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "core/io/JsonReader.hpp"
#include "core/run/SceneRunner.hpp"
#include "models/PoreWater.hpp"
#include "scenes/SceneTypes.hpp"
#include "tests/SphereInDie.hpp"
#include "tests/TestRuns.hpp"

using namespace gp;
using gp::test::run_quietly;

namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

TEST_CASE("Pore water: no pressure while air is left, K_w times the water's compression once the pores are full",
          "[pore_water][unit]") {
  PoreWater pw;  // volumes in binary fractions, so that "exactly full" is exact
  pw.bulk_modulus = 2.2e9;
  pw.solid_volume = 0.5;
  pw.water_volume = 0.25;
  CHECK(pw.pressure(1.0) == 0.0);  // 0.5 of pores, 0.25 of water: air left
  CHECK(pw.saturation(1.0) == 0.5);
  CHECK(pw.pressure(0.75) == 0.0);  // exactly full
  CHECK(pw.saturation(0.75) == 1.0);
  // 1 % of the water's volume squeezed out of the pore space: u = 0.01 K_w.
  CHECK(pw.pressure(0.75 - 0.0025) == Approx(0.01 * 2.2e9).epsilon(1e-9));
  pw.water_volume = 0;  // a dry compact has no pore pressure, however dense
  CHECK(pw.pressure(0.1) == 0.0);
}

TEST_CASE("A sphere pressed in a die whose pores fill: the punch force splits into Hertz's and the water's, as Terzaghi says",
          "[scene][die_pressing][pore_water]") {
  // A glass sphere (R 0.5 mm) between the steel floor and punch of a 2 mm die holds water that fills
  // the die's pores once the punch has compressed the sphere by c_s = 3 um. Pressed to F = 10 N, the
  // compression c solves F = F_Hertz(c) + A u(c), with F_Hertz = 2^(-1/2) (4/3) E* sqrt(R) c^(3/2)
  // (two equal Hertz contacts in series, each taking c / 2) and u = K_w A (c - c_s) / V_w.
  const double R = 5e-4, Rd = 1e-3, F = 10.0, K = 2.2e9, cs = 3e-6;
  const double A = kPi * Rd * Rd, Vs = 4.0 / 3.0 * kPi * R * R * R;
  const double Vw = A * (2 * R - cs) - Vs;
  const double X = Vw * 1000.0 / (Vs * 2500.0), w = 100 * X / (1 + X);  // wet-basis moisture that holds Vw
  const auto scene = [&](const char* pore_water) {
    json j = test::sphere_in_die(R, Rd, w);
    const json pressing{{"punch_speed_m_s", 0.002}, {"target_stress_Pa", F / A}, {"hold_s", 1e-4}, {"withdraw", true},
                             {"relax_s", 2e-4}, {"report", {{"stress_Pa", 1e6}}},
                             {"pore_water", {{"model", pore_water}, {"bulk_modulus_Pa", K}}}};
    for (const auto& [k, v] : pressing.items()) j["die_pressing"][k] = v;
    return j;
  };
  const auto dir = std::filesystem::temp_directory_path() / "gp_pore_water";
  std::filesystem::create_directories(dir);
  const auto run = [&](const char* pore_water) {
    const SceneSpec spec = read_scene_text(scene(pore_water).dump(), (dir / "sphere.json").string());
    BuiltScene b = build_scene(spec, make_scene_controller(spec));
    return run_quietly(spec, b, (dir / pore_water).string()).summary;
  };
  // The analytic compression at F, with and without the water.
  const double es = 1.0 / ((1 - 0.22 * 0.22) / 6.3e10 + (1 - 0.3 * 0.3) / 2.1e11);
  const auto hertz = [&](double c) { return 4.0 / 3.0 * es * std::sqrt(R) * std::pow(0.5 * c, 1.5); };
  const auto water = [&](double c) { return c > cs ? K * A * A * (c - cs) / Vw : 0.0; };
  const auto solve = [&](bool with_water) {
    double lo = 0, hi = 1e-4;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (hertz(mid) + (with_water ? water(mid) : 0.0) < F ? lo : hi) = mid;
    }
    return lo;
  };
  const double c_wet = solve(true), c_dry = solve(false);
  REQUIRE(c_wet > cs);  // the pores fill before the target: the water takes part
  const auto wet = run("undrained"), none = run("none"), drained = run("drained");
  const double h_wet = wet.at("bed_height_m") * (1 - wet.at("strain_at_max_stress"));
  const double h_none = none.at("bed_height_m") * (1 - none.at("strain_at_max_stress"));
  INFO("moisture " << w << " wt.%; compression at 10 N: analytic " << c_wet << " m with the water, " << c_dry << " m without; run "
                   << 2 * R - h_wet << " and " << 2 * R - h_none << " m; pore pressure at the peak " << wet.at("max_pore_pressure_Pa")
                   << " Pa, analytic " << water(c_wet) / A << " Pa");
  // The stop: the total force, not the contact force, reaches F.
  CHECK(wet.at("max_stress_Pa") * A == Approx(F).epsilon(0.01));
  // The compression and the water's share of F follow Hertz and K_w (the punch lands within a step's travel).
  CHECK(2 * R - h_wet == Approx(c_wet).epsilon(0.01));
  CHECK(wet.at("max_pore_pressure_Pa") == Approx(water(c_wet) / A).epsilon(0.005));
  CHECK(wet.at("max_pore_pressure_Pa") > 0.3 * F / A);  // the water carries a real share: the check can fail
  // The pores filled at c_s: strain c_s / 2R from the punch's first touch at the sphere's top.
  CHECK(wet.at("strain_saturated") == Approx(cs / (2 * R)).epsilon(0.02));
  // Volume balance: the compact keeps its solids and its water less the water's compression, u / K_w.
  CHECK(A * h_wet == Approx(Vs + Vw * (1 - wet.at("max_pore_pressure_Pa") / K)).epsilon(1e-6));
  // Without the pore water the sphere alone carries F and is compressed further, past the water's room.
  CHECK(2 * R - h_none == Approx(c_dry).epsilon(0.01));
  CHECK(c_dry > 1.5 * c_wet);
  CHECK(none.count("max_pore_pressure_Pa") == 0);
  // Unloaded, the water presses on nothing: the sphere is whole again (2R high), as without water.
  CHECK(wet.at("compact_height_after_unloading_m") == Approx(2 * R).epsilon(1e-5));
  // Drained, the water the pores cannot hold leaves the die: the sphere alone carries F (as without
  // water), and the compact keeps only the water that fits its pores at the deepest punch position.
  const double h_drained = drained.at("bed_height_m") * (1 - drained.at("strain_at_max_stress"));
  CHECK(2 * R - h_drained == Approx(c_dry).epsilon(0.01));
  CHECK(drained.count("max_pore_pressure_Pa") == 0);
  const double kept = (A * h_drained - Vs) * 1000.0, water0 = Vw * 1000.0;
  CHECK(drained.at("water_squeezed_out_kg") == Approx(water0 - kept).epsilon(1e-3));
  const double solids = Vs * 2500.0;
  CHECK(drained.at("green_density_wet_after_unloading_kg_m3") == Approx((solids + kept) / (A * 2 * R)).epsilon(1e-3));
  CHECK(drained.at("strain_saturated") == Approx(cs / (2 * R)).epsilon(0.02));
}
