// Rigid multi-sphere clumps (the wheat grains of Sarnavi et al. 2013): mass properties of a union of spheres with
// overlaps counted once; a torque-free symmetric top precesses as Euler's equations say, stays rigid
// and keeps its energy; clumps poured into a frictionless box rest on the floor with their weight,
// never touch their own members, and a run stopped and resumed is the run left alone.
#include <numbers>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <omp.h>
#include <sstream>

#include "core/engine/Clumps.hpp"
#include "core/engine/Integrator.hpp"
#include "core/io/JsonReader.hpp"
#include "core/run/SceneRunner.hpp"
#include "scenes/SceneTypes.hpp"
#include "tests/TestSystems.hpp"

using namespace gp;
using namespace gp::test;
namespace fs = std::filesystem;

namespace {
constexpr double kPi = std::numbers::pi;

json box_scene(double mu, double stop) {
  return {{"scene", "generic"},
          {"materials", {{{"name", "wheat"}, {"density_kg_m3", 1200}, {"young_Pa", 5e7}, {"poisson", 0.3}},
                         {{"name", "steel"}, {"density_kg_m3", 7800}, {"young_Pa", 2e11}, {"poisson", 0.3}}}},
          {"interactions", {{{"materials", {"wheat", "wheat"}}, {"restitution", 0.3}, {"sliding_friction", mu}},
                            {{"materials", {"wheat", "steel"}}, {"restitution", 0.3}, {"sliding_friction", 0.0}}}},
          {"particles", {{"generator", "random_insertion"}, {"count", 120}, {"material", "wheat"}, {"seed", 2},
                         {"clump", {{"preset", "wheat_4"}}},
                         {"region", {{"type", "box"}, {"min_m", {0, 0, 0}}, {"max_m", {0.03, 0.03, 0.08}}}}}},
          {"walls", {{{"name", "box"}, {"type", "box"}, {"material", "steel"}, {"min_m", {0, 0, 0}}, {"max_m", {0.03, 0.03, 0.1}}}}},
          {"time_step", {{"fraction_of_critical", 0.5}}},
          {"stop", {{"time_s", stop}}},
          {"output", {{"series_interval_s", stop / 20}}}};
}
// A clump scene run on one thread into a temporary folder; the built scene stays for the checks.
struct ClumpRun {
  BuiltScene b;
  RunOutcome r;
  std::string log;
};
ClumpRun run_clump_scene(const json& scene, const std::string& name) {
  omp_set_num_threads(1);
  const SceneSpec spec = read_scene_text(scene.dump(), name + ".json");
  ClumpRun run{build_scene(spec, make_scene_controller(spec)), {}, {}};
  RunOptions opt;
  opt.out_dir = (fs::temp_directory_path() / ("gp_" + name)).string();
  opt.quiet = true;
  std::ostringstream log;
  run.r = run_scene(spec, run.b, opt, log);
  run.log = log.str();
  return run;
}
}  // namespace

TEST_CASE("Clump mass properties: one sphere, two overlapping spheres counted once, the wheat presets", "[clump]") {
  const double r = 1e-3;
  const ClumpShape one = make_clump_shape({{{0.5e-3, 0, 0, r}}}, "one");
  const double v = 4.0 / 3.0 * kPi * r * r * r;
  CHECK(one.volume == Approx(v).epsilon(2e-3));
  CHECK(one.inertia.x == Approx(0.4 * v * r * r).epsilon(4e-3));
  CHECK(one.inertia.z == Approx(0.4 * v * r * r).epsilon(4e-3));
  CHECK(norm(one.centre[0]) < 1e-6 * r);  // the centre of mass is the sphere's centre
  // Two equal spheres d apart: the union's volume is 2 V minus the lens, pi (4r + d)(2r - d)^2 / 12.
  const double d = 1.2e-3;
  const ClumpShape two = make_clump_shape({{{0, 0, 0, r}}, {{d, 0, 0, r}}}, "two");
  CHECK(two.volume == Approx(2 * v - kPi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12).epsilon(2e-3));
  CHECK(norm(two.centre[0] + two.centre[1]) < 1e-3 * r);  // centre of mass half-way
  CHECK(two.bounding_radius == Approx(0.5 * d + r).epsilon(1e-9));
  // The principal frame puts the long axis first (smallest moment).
  CHECK(std::abs(two.centre[0].x) == Approx(0.5 * d).epsilon(1e-6));
  CHECK(two.inertia.x < two.inertia.y);
  std::vector<std::array<double, 4>> s4, s8;
  REQUIRE(clump_preset("wheat_4", s4));
  REQUIRE(clump_preset("wheat_8", s8));
  const ClumpShape w4 = make_clump_shape(s4, "wheat_4"), w8 = make_clump_shape(s8, "wheat_8");
  INFO("wheat_4 " << w4.volume * 1e9 << " mm3, wheat_8 " << w8.volume * 1e9 << " mm3");
  CHECK(w4.bounding_radius == Approx(3.35e-3).epsilon(1e-6));  // 6.7 mm long
  CHECK(w4.volume < 4 * 4.0 / 3.0 * kPi * std::pow(1.5e-3, 3));  // overlaps counted once
  CHECK(w8.volume > w4.volume);
}

TEST_CASE("A torque-free symmetric clump precesses at L / I_perp about its angular momentum, stays rigid and keeps its energy", "[clump][rigid]") {
  Interaction ia;
  System s = one_material_system(Material{"p", 1000, 1e8, 0.3}, ia);
  s.gravity = {};
  std::vector<std::array<double, 4>> sp;
  clump_preset("wheat_4", sp);
  const ClumpShape shape = make_clump_shape(sp, "wheat_4");
  const std::array<double, 4> q0 = {1, 0, 0, 0};
  add_clump(s, shape, {0, 0, 0}, q0, 1000, 0);
  // Angular momentum 30 degrees off the symmetry (long, body x) axis.
  const Vec3 I = s.clumps.inertia[0];
  REQUIRE(I.y == Approx(I.z).epsilon(1e-3));  // symmetric top
  const double th = kPi / 6, Lm = 1e-9;
  s.clumps.L[0] = {Lm * std::cos(th), Lm * std::sin(th), 0};
  const Vec3 w0 = clump_angular_velocity(s.clumps, 0);
  auto ck = kernel(s);
  s.dt = 2e-3 / norm(w0);  // 3000 steps a turn
  start(s, *ck, 1e-4);
  clumps_gather(s);
  const double e0 = clumps_kinetic_energy(s);
  auto axis = [&] { return rotate(&s.clumps.q[0], {1, 0, 0}); };
  const Vec3 Lhat = s.clumps.L[0] / norm(s.clumps.L[0]);
  const double cos0 = dot(axis(), Lhat);
  const int steps = 20000;
  for (int k = 0; k < steps; ++k) step(s, *ck);
  // Euler: the symmetry axis circles L at the angle it started at, at the rate |L| / I_perp.
  const Vec3 a = axis();
  CHECK(dot(a, Lhat) == Approx(cos0).epsilon(1e-5));  // the midpoint turn: 2e-6 here, 3e-3 with a first-order turn
  const Vec3 e1 = Vec3{1, 0, 0} - Lhat * Lhat.x, e2 = cross(Lhat, e1);
  const double phase = std::atan2(dot(a, e2) / norm(e2), dot(a, e1) / norm(e1));
  const double total = Lm / (0.5 * (I.y + I.z)) * steps * s.dt;  // about 9 rad
  const double expect = std::remainder(total, 2 * kPi);
  INFO("precession phase " << phase << ", Euler " << expect << " of " << total << " rad in all");
  // Within 3e-4 of the angle precessed (the grid's moments are symmetric to about 1e-3).
  CHECK(std::abs(std::remainder(phase - expect, 2 * kPi)) < 3e-4 * total);
  CHECK(clumps_kinetic_energy(s) == Approx(e0).epsilon(1e-6));
  // Rigid: the members keep their distances.
  for (int m = 1; m < 4; ++m) CHECK(norm(s.p.x[m] - s.p.x[0]) == Approx(norm(shape.centre[m] - shape.centre[0])).epsilon(1e-12));
}

TEST_CASE("Clumps poured into a frictionless box rest on the floor with their weight and never touch their own members", "[clump][statics]") {
  const ClumpRun run = run_clump_scene(box_scene(0.5, 0.6), "clumps_box");
  const RunOutcome& r = run.r;
  INFO(run.log);
  REQUIRE(r.exit_code == 0);
  const System& s = run.b.sys;
  REQUIRE(s.clumps.size() == 120);
  REQUIRE(s.p.size() == 480);
  double weight = 0;
  for (double m : s.clumps.m) weight += m * 9.81;
  double floor = 0;
  for (const Wall& w : s.walls)
    if (w.name == "box/z-") floor = w.normal_force;
  CHECK(floor == Approx(weight).epsilon(5e-3));
  // The solid volume (porosity) counts a clump's overlaps once: its mass over the density.
  double spheres = 0;
  for (double r : s.p.r) spheres += 4.0 / 3.0 * kPi * r * r * r;
  CHECK(s.solid_volume == Approx(weight / 9.81 / 1200).epsilon(1e-12));
  CHECK(s.solid_volume < 0.95 * spheres);
  for (std::size_t q = 0; q < s.pairs.size(); ++q) REQUIRE(s.p.clump[s.pairs.first[q]] != s.p.clump[s.pairs.second[q]]);
  CHECK(r.summary.at("kinetic_energy_J") < 1e-6 * weight * 0.03);  // at rest
}

TEST_CASE("A clump run stopped and resumed gives the uninterrupted run's results bit for bit", "[clump][checkpoint]") {
  omp_set_num_threads(1);
  const SceneSpec spec = read_scene_text(box_scene(0.5, 0.15).dump(), "clumps.json");
  auto run = [&](const std::string& dir, long stop) {
    BuiltScene b = build_scene(spec, make_scene_controller(spec));
    RunOptions opt;
    opt.out_dir = dir;
    fs::remove_all(dir);
    opt.quiet = true;
    opt.stop_at_step = stop;
    std::ostringstream log;
    return run_scene(spec, b, opt, log);
  };
  const std::string whole = (fs::temp_directory_path() / "gp_clumps_whole").string(), part = (fs::temp_directory_path() / "gp_clumps_part").string();
  const RunOutcome a = run(whole, -1);
  REQUIRE(a.exit_code == 0);
  REQUIRE(run(part, long(a.summary.at("steps")) / 2).exit_code == kExitStoppedAtStep);
  RunOptions opt;
  opt.quiet = true;
  opt.checkpoint_every_s = -1;
  std::ostringstream log;
  const RunOutcome b = resume_run(part, opt, 1, scene_types(), log);
  REQUIRE(b.exit_code == 0);
  REQUIRE(b.rows.size() == a.rows.size());
  for (std::size_t r = 0; r < a.rows.size(); ++r)
    for (std::size_t c = 0; c < a.rows[r].size(); ++c) REQUIRE(std::memcmp(&a.rows[r][c], &b.rows[r][c], sizeof(double)) == 0);
}

TEST_CASE("Plane-strain clumps stay in their plane bit for bit, turn only about y, and rest on the floor with their weight",
          "[clump][plane_strain]") {
  // Two-sphere grains (the 2D silo's elongated grains), 0.6 mm apart, 0.5 mm radius, poured into a
  // 2D box 12 mm wide (grain friction 0.3, frictionless walls), as discs in the x-z plane y = 0.
  json j = box_scene(0.3, 0.5);
  j["plane_strain"] = true;
  j["particles"]["count"] = 40;
  j["particles"]["clump"] = {{"spheres_m", {-0.3e-3, 0, 0, 0.5e-3, 0.3e-3, 0, 0, 0.5e-3}}};
  j["particles"]["region"] = {{"type", "box"}, {"min_m", {0, -0.5e-3, 0}}, {"max_m", {0.012, 0.5e-3, 0.03}}};
  j["walls"] = {{{"name", "left"}, {"type", "plane"}, {"material", "steel"}, {"point_m", {0, 0, 0}}, {"normal", {1, 0, 0}}},
                {{"name", "right"}, {"type", "plane"}, {"material", "steel"}, {"point_m", {0.012, 0, 0}}, {"normal", {-1, 0, 0}}},
                {{"name", "floor"}, {"type", "plane"}, {"material", "steel"}, {"point_m", {0, 0, 0}}, {"normal", {0, 0, 1}}}};
  const ClumpRun run = run_clump_scene(j, "planar_clumps");
  const RunOutcome& r = run.r;
  INFO(run.log);
  REQUIRE(r.exit_code == 0);
  const System& s = run.b.sys;
  REQUIRE(s.clumps.size() == 40);
  const double y0 = s.p.x[0].y;
  for (std::size_t i = 0; i < s.p.size(); ++i) REQUIRE(s.p.x[i].y == y0);  // in the plane, exactly
  double weight = 0, turned = 0;
  for (std::size_t k = 0; k < s.clumps.size(); ++k) {
    REQUIRE(s.clumps.L[k].x == 0);
    REQUIRE(s.clumps.L[k].z == 0);
    REQUIRE(s.clumps.v[k].y == 0);
    weight += s.clumps.m[k] * 9.81;
    turned += std::abs(s.clumps.q[4 * k + 2]);  // the grains were placed and came to rest turned about y
  }
  CHECK(turned > 0.1 * double(s.clumps.size()));
  double floor = 0;
  for (const Wall& w : s.walls)
    if (w.name == "floor") floor = w.normal_force;
  CHECK(floor == Approx(weight).epsilon(5e-3));  // frictionless side walls carry none of it
  CHECK(r.summary.at("kinetic_energy_J") < 1e-6 * weight * 0.03);

  // Spheres off the plane are refused, naming the field.
  json bad = j;
  bad["particles"]["clump"] = {{"spheres_m", {-0.3e-3, 0, 0, 0.5e-3, 0.3e-3, 0.1e-3, 0, 0.5e-3}}};
  try {
    read_scene_text(bad.dump(), "planar_clumps.json");
    FAIL("no error for a grain off the plane");
  } catch (const SceneError& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("planar_clumps.json: /particles/clump/spheres_m: plane strain"));
  }
  json preset = j;
  preset["particles"]["clump"] = {{"preset", "wheat_8"}};
  try {
    read_scene_text(preset.dump(), "planar_clumps.json");
    FAIL("no error for the 8-sphere wheat grain in plane strain");
  } catch (const SceneError& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("give \"spheres_m\" with y = 0"));
  }
}
