// Wall motion stages, rolling resistance, the insertion generator, and the stability monitor.
#include <numbers>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <hdf5.h>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/JsonReader.hpp"
#include "core/run/SceneRunner.hpp"
#include "core/engine/TimeStep.hpp"
#include "generators/RandomInsertion.hpp"
#include "scenes/SceneTypes.hpp"
#include "tests/TestSystems.hpp"

using namespace gp;
using namespace gp::test;

TEST_CASE("Wall stages: move until a coordinate, hold, move back, move until a force", "[walls][motion]") {
  Interaction ia;
  ia.restitution = 0.5;
  System s = one_material_system(glass(), ia);
  Wall w;
  w.type = Wall::Type::Plane;
  w.normal = {0, 0, -1};
  w.point = w.initial_point = w.motion.stage_start = {0, 0, 0.01};
  MotionStage a, h, back;
  a.kind = MotionStage::Kind::Move;
  a.velocity = {0, 0, -0.1};
  a.until = MotionStage::Until::Coordinate;
  a.axis = 2;
  a.value = 0.004;
  h.kind = MotionStage::Kind::Hold;
  h.until = MotionStage::Until::Time;
  h.value = 0.01;
  back.kind = MotionStage::Kind::MoveBack;
  back.speed = 0.2;
  w.motion.stages = {a, h, back};
  s.walls.push_back(w);
  s.dt = 1e-5;
  double t_reach = -1, t_hold_end = -1;
  for (int n = 0; n < 20000 && !s.walls[0].motion.done(); ++n) {
    const int before = s.walls[0].motion.current;
    move_walls(s);
    s.time += s.dt;
    advance_wall_stages(s);
    if (before == 0 && s.walls[0].motion.current == 1) t_reach = s.time;
    if (before == 1 && s.walls[0].motion.current == 2) t_hold_end = s.time;
  }
  CHECK(s.walls[0].motion.done());
  CHECK(t_reach == Approx(0.06).epsilon(1e-6));                 // 6 mm at 0.1 m/s, landing exactly on z
  CHECK(t_hold_end - t_reach == Approx(0.01).epsilon(1e-6));
  CHECK(s.walls[0].point.z == Approx(0.01).epsilon(1e-12));    // back where it started
  CHECK(s.time - t_hold_end == Approx(0.03).margin(2e-5));     // 6 mm at 0.2 m/s

  // Punch pressing a sphere on the floor until the force exceeds 0.05 N.
  System q = one_material_system(glass(), ia);
  const double R = 1e-3;
  q.p.add({0, 0, R}, R, 2500, 0);
  q.gravity = {};
  Wall floor;
  floor.type = Wall::Type::Plane;
  floor.normal = {0, 0, 1};
  Wall punch;
  punch.type = Wall::Type::Plane;
  punch.normal = {0, 0, -1};
  punch.point = punch.initial_point = punch.motion.stage_start = {0, 0, 2 * R};
  MotionStage press;
  press.kind = MotionStage::Kind::Move;
  press.velocity = {0, 0, -1e-3};
  press.until = MotionStage::Until::Force;
  press.value = 0.05;
  punch.motion.stages = {press};
  q.walls = {floor, punch};
  auto k = kernel(q);
  q.dt = 0.05 * rayleigh_time_step(q);
  start(q, *k, 0.1 * R);
  for (int n = 0; n < 2000000 && !q.walls[1].motion.done(); ++n) step(q, *k);
  REQUIRE(q.walls[1].motion.done());
  CHECK(q.walls[1].normal_force >= 0.05);
  CHECK(q.walls[1].normal_force < 0.0505);
}

namespace {
// A soft sphere (E 10 MPa) just touching a floor under gravity, mu 0.8, mu_r 0.05, e 0.3: the
// rolling-resistance tests' set-up.
System soft_sphere_on_floor(double R) {
  Interaction ia;
  ia.restitution = 0.3;
  ia.sliding_friction = 0.8;
  ia.rolling_friction = 0.05;
  System s = one_material_system(Material{"soft", 2500, 1e7, 0.3}, ia);
  s.gravity = {0, 0, -9.81};
  s.walls.push_back(floor_plane(0));
  s.p.add({0, 0, R * 0.999}, R, 2500, 0);
  return s;
}
}  // namespace

TEST_CASE("Rolling resistance decelerates a rolling sphere at 5/7 mu_r g", "[contact][rolling]") {
  // A sphere rolling without slip on a plane under a resisting moment mu_r m g R:
  //   a = -mu_r g / (1 + I/(m R^2)) = -5/7 mu_r g (both rolling models, while the spring one slips).
  for (const std::string model : {"constant_torque", "elastic_plastic"}) {
    const double R = 1e-3;
    System s = soft_sphere_on_floor(R);
    auto k = kernel(s, "hertz_mindlin", model);
    s.dt = 0.05 * rayleigh_time_step(s);
    start(s, *k, 0.1 * R);
    for (int n = 0; n < 20000; ++n) step(s, *k);  // come to rest on the floor
    const double v0 = 0.05;
    s.p.v[0] = {v0, 0, s.p.v[0].z};
    s.p.w[0] = {0, v0 / R, 0};
    const double t0 = s.time;
    for (int n = 0; n < 20000; ++n) step(s, *k);
    const double a = (s.p.v[0].x - v0) / (s.time - t0);
    INFO(model << ": deceleration " << a);
    CHECK(a == Approx(-5.0 / 7.0 * 0.05 * 9.81).epsilon(0.03));
  }
}

TEST_CASE("Constant-torque rolling stops a spin at mu_r Fn R / I and holds it at rest, without chattering, under heavy load",
          "[contact][rolling][constant_torque]") {
  // A sphere pressed onto the floor (gravity 1000 g, so that one step's torque changes the spin by
  // far more than the final spin allowed) twisting about the normal: no tangential force, only the
  // rolling moment M = mu_r Fn R against the spin. It decelerates at M / I, to rest near
  // t = w0 I / M, and then stays at rest. The law's sign function alone would flip the spin every
  // step with an amplitude of M dt / I; the cap (RollingFriction.hpp) instead takes the last
  // 12 M dt / I of spin away geometrically, by 1/12 a step, never reversing it.
  const double R = 1e-3;
  System s = soft_sphere_on_floor(R);
  s.gravity = {0, 0, -9810};
  auto k = kernel(s, "hertz_mindlin", "constant_torque");
  s.dt = 0.05 * rayleigh_time_step(s);
  start(s, *k, 0.1 * R);
  for (int n = 0; n < 40000; ++n) step(s, *k);  // come to rest on the floor
  REQUIRE(std::abs(s.p.v[0].z) < 1e-6);
  const double fn = s.p.m[0] * 9810, inertia = 1 / s.p.inv_inertia[0];
  const double alpha = 0.05 * fn * R / inertia;  // [rad/s^2]
  const double jump = alpha * s.dt;             // spin change of one full-torque step
  const double w0 = 2000 * jump;
  s.p.w[0] = {0, 0, w0};
  const double t0 = s.time;
  double t_stop = -1, lowest = w0, after = 0, at_12 = -1;
  for (int n = 0; n < 4000; ++n) {
    step(s, *k);
    lowest = std::min(lowest, s.p.w[0].z);
    if (at_12 < 0 && s.p.w[0].z <= 12 * jump) at_12 = s.time - t0;
    if (t_stop < 0 && s.p.w[0].z <= 0.5 * jump) t_stop = s.time - t0;
    if (t_stop >= 0 && s.time - t0 > t_stop + 300 * s.dt) after = std::max(after, norm(s.p.w[0]));
  }
  INFO("spin down to 12 steps' torque after " << at_12 << " s (constant torque: " << (w0 - 12 * jump) / alpha << " s), to half a step's after "
                                               << t_stop << " s; lowest spin " << lowest / jump << ", largest 300 steps later "
                                               << after / jump << " of one step's torque");
  // At the full constant torque down to the cap, to the step.
  CHECK(at_12 == Approx((w0 - 12 * jump) / alpha).margin(1.01 * s.dt));
  // Then geometric: ln(24) / ln(12/11) = 37 steps to half a step's torque.
  CHECK(t_stop - at_12 == Approx(37 * s.dt).margin(2 * s.dt));
  CHECK(lowest >= 0);  // never turned round
  CHECK(after < 1e-6 * jump);
}

TEST_CASE("Elastic rolling spring below its cap: a rocking sphere swings at the springs' period", "[contact][rolling]") {
  // A sphere resting on a plane, rocked so gently that the rolling moment stays below its cap and
  // the tangential force below friction. Its centre x and its turn R theta then obey
  //   m x'' = -kt (x - R theta),   I theta'' = -kr theta + R kt (x - R theta)
  // with Mindlin's kt = 8 G* a and the rolling spring kr = kt R*^2 (R* = R on a wall). Started on
  // the slow mode's shape, it swings at the slow mode's frequency, computed here from E and nu.
  const double R = 1e-3;
  System s = soft_sphere_on_floor(R);
  const Material soft = s.materials[0];
  Interaction ia = s.interactions.get(0, 0);
  auto k = kernel(s, "hertz_mindlin", "elastic_plastic");
  s.dt = 0.05 * rayleigh_time_step(s);
  start(s, *k, 0.1 * R);
  for (int n = 0; n < 20000; ++n) step(s, *k);  // come to rest on the floor
  ia.restitution = 1.0;                         // then no damping: the period is the undamped one
  s.interactions.set(0, 0, ia);
  k = kernel(s, "hertz_mindlin", "elastic_plastic");
  // The springs from the materials: Hertz contact under the weight, then Mindlin.
  const double m = s.p.m[0], I = 0.4 * m * R * R, W = m * 9.81;
  const double estar = soft.young / (2 * (1 - soft.poisson * soft.poisson));
  const double gstar = soft.young / (2 * (1 + soft.poisson)) / (2 * (2 - soft.poisson));
  const double a = std::cbrt(3 * W * R / (4 * estar));  // contact radius
  const double kt = 8 * gstar * a, kr = kt * R * R;
  // det(K - w^2 M) = 0 for M = diag(m, I/R^2), K = [[kt, -kt], [-kt, kt + kr/R^2]] in (x, R theta).
  const double c2 = m * I / (R * R), c1 = -(m * (kt + kr / (R * R)) + kt * I / (R * R)), c0 = kt * kr / (R * R);
  const double w2 = (-c1 - std::sqrt(c1 * c1 - 4 * c2 * c0)) / (2 * c2);
  const double shape = (kt - w2 * m) / kt;  // R theta / x on the slow mode
  const double period = 2 * std::numbers::pi / std::sqrt(w2);
  // An amplitude of 0.3 of the cap: kr theta_max = 0.3 mu_r R W.
  const double theta_max = 0.3 * ia.rolling_friction * R * W / kr, V = theta_max * R / shape * std::sqrt(w2);
  s.p.v[0] = {V, 0, s.p.v[0].z};
  s.p.w[0] = {0, shape * V / R, 0};
  // Times at which vx changes sign from + to -, interpolated within the step.
  std::vector<double> down;
  double prev = s.p.v[0].x;
  while (down.size() < 6 && s.time < 20 * period + 1) {
    step(s, *k);
    const double vx = s.p.v[0].x;
    if (prev > 0 && vx <= 0) down.push_back(s.time - s.dt * vx / (vx - prev));
    prev = vx;
  }
  REQUIRE(down.size() == 6);
  const double measured = (down.back() - down.front()) / 5;
  INFO(std::setprecision(9) << "period " << measured << " s, expected " << period << " s (pure rolling would give "
                 << 2 * std::numbers::pi * std::sqrt((I + m * R * R) / kr) << " s)");
  CHECK(measured == Approx(period).epsilon(5e-5));  // measured: 7e-6
}

TEST_CASE("Random insertion: no overlaps, inside the region, same seed same spheres", "[generators]") {
  InsertionSpec ins;
  ins.count = 2000;
  ins.density = 2500;
  ins.size.kind = SizeDistribution::Kind::Normal;
  ins.size.a = 5e-4;
  ins.size.b = 5e-5;
  ins.size.min = 3.5e-4;
  ins.size.max = 6.5e-4;
  ins.region.kind = InsertionRegion::Kind::Cylinder;
  ins.region.radius = 0.01;
  ins.region.zmin = 0;
  ins.region.zmax = 0.03;
  ins.seed = 42;
  Particles a, b, c;
  insert_random(ins, a);
  insert_random(ins, b);
  ins.seed = 43;
  insert_random(ins, c);
  REQUIRE(a.size() == 2000);
  CHECK(a.x.size() == b.x.size());
  bool same = true, differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    same = same && norm2(a.x[i] - b.x[i]) == 0 && a.r[i] == b.r[i];
    differs = differs || norm2(a.x[i] - c.x[i]) > 0;
  }
  CHECK(same);
  CHECK(differs);
  CHECK(brute_force_pairs(a, 0.0).empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(std::hypot(a.x[i].x, a.x[i].y) + a.r[i] <= 0.01 + 1e-15);
    CHECK(a.x[i].z - a.r[i] >= 0);
    CHECK(a.x[i].z + a.r[i] <= 0.03);
    CHECK(a.r[i] >= 3.5e-4);
    CHECK(a.r[i] <= 6.5e-4);
  }
}

namespace {
// Cells of series.csv that are not finite numbers, outside the columns that are NaN by design
// before pressing starts (the inertial number and the kinetic-to-work ratio).
int nonfinite_series_values(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> names;
  for (std::stringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  int bad = 0;
  while (std::getline(f, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t c = 0; std::getline(row, cell, ','); ++c) {
      if (c < names.size() && (names[c] == "inertial_number" || names[c] == "kinetic_to_work_ratio")) continue;
      if (!std::isfinite(std::strtod(cell.c_str(), nullptr))) ++bad;
    }
  }
  return bad;
}

const char* kUnstableScene = R"({
  "scene": "generic",
  "materials": [{"name": "m", "density_kg_m3": 2500, "young_Pa": 1e7, "poisson": 0.3}],
  "interactions": [{"materials": ["m", "m"], "restitution": 0.9, "sliding_friction": 0.3}],
  "particles": {"generator": "random_insertion", "count": 300, "material": "m", "seed": 3,
                "radius_m": {"distribution": "constant", "value_m": 0.0005},
                "region": {"type": "box", "min_m": [0, 0, 0], "max_m": [0.01, 0.01, 0.01]}},
  "walls": [{"name": "box", "type": "box", "material": "m", "min_m": [0, 0, 0], "max_m": [0.01, 0.01, 0.01]}],
  "time_step": {"fraction_of_critical": FRACTION, "allow_large_time_step": true},
  "stop": {"time_s": 0.05},
  "output": {"progress_interval_s": 1000}
})";
}  // namespace

TEST_CASE("A run that goes unstable stops with exit code 3, a diagnosis and the last good state", "[monitor]") {
  for (const char* fraction : {"0.2", "5.0"}) {
    std::string text = kUnstableScene;
    text.replace(text.find("FRACTION"), 8, fraction);
    const SceneSpec spec = read_scene_text(text, "unstable.json");
    BuiltScene b = build_scene(spec, make_scene_controller(spec));
    RunOptions opt;
    opt.out_dir = (std::filesystem::temp_directory_path() / ("gp_monitor_" + std::string(fraction))).string();
    opt.quiet = true;
    std::ostringstream log;
    const RunOutcome r = run_scene(spec, b, opt, log);
    INFO("fraction " << fraction << "\n" << log.str());
    if (std::string(fraction) == "0.2") {
      CHECK(r.exit_code == 0);
      continue;
    }
    CHECK(r.exit_code == 3);
    CHECK((r.diagnosis.find("overlap") != std::string::npos || r.diagnosis.find("kinetic energy") != std::string::npos ||
           r.diagnosis.find("non-finite") != std::string::npos));
    CHECK(r.diagnosis.find("at step") != std::string::npos);
    CHECK(r.diagnosis.find("particle") != std::string::npos);
    // The results file is readable and holds the last good state, all finite.
    hid_t f = H5Fopen((opt.out_dir + "/results.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(f >= 0);
    hid_t g = H5Gopen2(f, "snapshots/1", H5P_DEFAULT);
    REQUIRE(g >= 0);
    hid_t d = H5Dopen2(g, "position_m", H5P_DEFAULT);
    std::vector<double> x(300 * 3);
    REQUIRE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data()) >= 0);
    for (double v : x) CHECK(std::isfinite(v));
    H5Dclose(d);
    H5Gclose(g);
    H5Fclose(f);
    CHECK(nonfinite_series_values(opt.out_dir + "/series.csv") == 0);
  }
}

TEST_CASE("A die-pressing run at 5 x the stable step stops before it writes a non-finite row", "[monitor]") {
  // The stability stress test's dt_5 case: the bonded test bed blows up within 10 steps, faster than
  // the monitor's 50-step interval; the series rows (every 9 steps) are checked states too.
  std::ifstream in("tests/data/small_press.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["time_step"] = {{"fraction_of_critical", 5.0}, {"allow_large_time_step", true}};
  const SceneSpec spec = read_scene_text(j.dump(), "tests/data/small_press.json");
  BuiltScene b = build_scene(spec, make_scene_controller(spec));
  RunOptions opt;
  opt.out_dir = (std::filesystem::temp_directory_path() / "gp_monitor_dt5").string();
  opt.quiet = true;
  std::ostringstream log;
  const RunOutcome r = run_scene(spec, b, opt, log);
  INFO(log.str());
  CHECK(r.exit_code == 3);
  CHECK(r.diagnosis.find("at step") != std::string::npos);
  CHECK(r.diagnosis.find("unstable") != std::string::npos);
  CHECK(nonfinite_series_values(opt.out_dir + "/series.csv") == 0);
}

TEST_CASE("Removing a bonded particle drops its bonds and renumbers the others, their state carried", "[bonds][removal]") {
  // A chain 0-1-2-3 with bonds (0,1), (1,2), (2,3), each with its own stored state. Removing particle
  // 1 leaves one bond, old (2,3), now (1,2) with all of its state; every bond array has one entry.
  System s = one_material_system(glass(), Interaction{});
  for (int k = 0; k < 4; ++k) s.p.add({2e-3 * k, 0, 0}, 1e-3, 2500, 0);
  for (int k = 0; k < 3; ++k) {
    s.bonds.add(k, k + 1, 1e-3, 2e-3);
    s.bonds.normal[k] = {1, 0, 0};
    s.bonds.tangential[k] = {0, 1e-6 * (k + 1), 0};
    s.bonds.torsion[k] = {1e-4 * (k + 1), 0, 0};
    s.bonds.bending[k] = {0, 0, 2e-4 * (k + 1)};
    s.bonds.plastic_strain[k] = 0.1 * (k + 1);
    s.bonds.broken[k] = 0;
    s.bonds.yielded[k] = k == 2;
  }
  s.sort_particles = false;
  s.search.skin = 1e-4;
  std::vector<char> gone(4, 0);
  gone[1] = 1;
  CHECK(remove_particles(s, gone) == 1);
  REQUIRE(s.p.size() == 3);
  REQUIRE(s.bonds.size() == 1);
  s.bonds.for_each_array([](const char* name, const auto& a) {
    INFO(name);
    CHECK(a.size() == 1);
  });
  CHECK(s.bonds.i[0] == 1);
  CHECK(s.bonds.j[0] == 2);
  CHECK(s.bonds.tangential[0].y == 1e-6 * 3);
  CHECK(s.bonds.torsion[0].x == 1e-4 * 3);
  CHECK(s.bonds.bending[0].z == 2e-4 * 3);
  CHECK(s.bonds.plastic_strain[0] == 0.1 * 3);
  CHECK(s.bonds.yielded[0] == 1);
  CHECK(s.p.id[1] == 2);  // the particle that was number 2
}
