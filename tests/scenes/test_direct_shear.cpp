// Jenike direct shear (Sarnavi et al. 2013; Przywara et al. 2024) on a small cell, in seconds: frictionless spheres shear at
// a far lower stress ratio tau/sigma than spheres with mu = 0.5; the servo holds the lid's normal
// stress while shearing; the lower ring takes the shear force the upper ring puts in (the grains'
// momentum changes little); and the shear cell's walls behave as the rings and rims they are.
#include <catch2/catch.hpp>

#include <cmath>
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

json scene(double mu) { return test::shear_cell_scene(mu, 0.00055); }

RunOutcome run(const json& j, const std::string& name) {
  omp_set_num_threads(1);  // 900 grains: one thread is faster than two
  const SceneSpec spec = read_scene_text(j.dump(), name + ".json");
  BuiltScene b = build_scene(spec, make_scene_controller(spec));
  return test::run_quietly(spec, b, (std::filesystem::temp_directory_path() / ("gp_shear_" + name)).string());
}

// What both cells must show for frictionless (smooth) and mu = 0.5 (rough) grains: tau/sigma at the
// reading below 0.3 and below half the rough one, the rough one in 0.3-0.9; the servo held sigma
// within 5 % on average while shearing, without a timeout; and the sideways force on the lower ring
// (its rim, the base) balances the one the upper parts take within 10 % of the shear force averaged
// over the shear phase (the grains' momentum changes little). `length`: the cell's D or L [m].
void check_friction_contrast(const RunOutcome& smooth, const RunOutcome& rough, double length) {
  const double r0 = smooth.summary.at("stress_ratio_at_reading"), r5 = rough.summary.at("stress_ratio_at_reading");
  CHECK(r0 > 0);
  CHECK(r0 < 0.3);
  CHECK(r0 < 0.5 * r5);
  CHECK(r5 > 0.3);
  CHECK(r5 < 0.9);
  for (const RunOutcome* r : {&smooth, &rough}) {
    CHECK(std::abs(r->summary.at("servo_normal_stress_deviation_mean")) < 0.05);
    CHECK(r->summary.at("servo_timeouts") == 0);
  }
  double f_up = 0, f_low = 0;
  int n = 0;
  for (const auto& row : rough.rows)
    if (row[1] == 4 && row[2] > 0.01 * length) { f_up += row[3]; f_low += row[7]; ++n; }
  REQUIRE(n > 10);
  INFO("mean shear force " << f_up / n << " N, lower reaction " << f_low / n << " N");
  CHECK(std::abs(f_low / n - f_up / n) < 0.1 * std::abs(f_up / n));
}

}  // namespace

TEST_CASE("Shear cell walls: rings open outside, rims are thin annuli", "[scene][shear]") {
  const SceneSpec spec = read_scene_text(scene(0.5).dump(), "cell.json");
  auto find = [&](const std::string& n) -> const Wall& {
    for (const Wall& w : spec.walls)
      if (w.name == n) return w;
    FAIL("no wall " << n);
    return spec.walls[0];
  };
  double dist;
  Vec3 n;
  const Wall& upper = find("cell/upper_ring");
  REQUIRE(upper.distance({0.005, 0, 0.004}, dist, n));  // inside, 1 mm from the wall
  CHECK(dist == Approx(0.001));
  CHECK(n.x == Approx(1));
  CHECK_FALSE(upper.distance({0.0065, 0, 0.004}, dist, n));  // beyond the ring: not its inner surface
  CHECK_FALSE(upper.distance({0.005, 0, 0.002}, dist, n));   // below the shear plane: the lower ring's
  const Wall& lower_rim = find("cell/lower_rim");
  REQUIRE(lower_rim.distance({0.0065, 0, 0.0035}, dist, n));  // on the lower ring's top face
  CHECK(dist == Approx(0.0005));
  CHECK(n.z == Approx(-1));
  CHECK_FALSE(lower_rim.distance({0.005, 0, 0.0035}, dist, n));   // over the opening
  CHECK_FALSE(lower_rim.distance({0.0065, 0, 0.0025}, dist, n));  // its centre passed the plate
  const Wall& upper_rim = find("cell/upper_rim");
  REQUIRE(upper_rim.distance({0.0065, 0, 0.0025}, dist, n));  // under the upper ring's bottom face
  CHECK(n.z == Approx(1));
  const Wall& lid = find("cell/lid");
  CHECK(lid.point.z == Approx(0.023));
  CHECK(lid.radius == Approx(0.006));
}

TEST_CASE("Direct shear: frictionless spheres shear far more easily than mu = 0.5 spheres, and the servo holds sigma",
          "[scene][shear]") {
  const RunOutcome smooth = run(scene(0.0), "mu0"), rough = run(scene(0.5), "mu5");
  WARN("direct shear: friction angle at dl/D = 0.05: mu = 0: " << smooth.summary.at("mobilised_friction_angle_deg")
                                                              << " deg, mu = 0.5: " << rough.summary.at("mobilised_friction_angle_deg") << " deg");
  // Frictionless sphere packings shear at tau/sigma of about 0.1-0.2 (friction angle 5-11 degrees,
  // from dilatancy alone); with mu = 0.5 dense packings reach 0.45-0.65 at the peak (friction angle
  // 24-33 degrees, e.g. Thornton 2000). The limits allow for a small cell of loose-poured grains.
  check_friction_contrast(smooth, rough, 0.012);
  for (const RunOutcome* r : {&smooth, &rough})
    CHECK(r->summary.at("peak_shear_stress_Pa") >= r->summary.at("shear_stress_at_reading_Pa") - 1e-9);
}

namespace {

// The 2D Jenike chamber of Przywara et al. 2024 in small: 300 discs of 0.2-0.3 mm radius (spheres in plane
// strain) in a box 10 mm long and 6 mm high, sheared at 5 kPa.
json box_scene(double mu) {
  json j = scene(mu);
  j["plane_strain"] = true;
  j["gravity_m_s2"] = {0, 0, -9.81};
  j["particles"]["count"] = 400;
  j["particles"]["radius_m"] = {{"distribution", "uniform"}, {"min_m", 0.0002}, {"max_m", 0.0003}};
  j["particles"]["region"] = {{"type", "box"}, {"min_m", {-0.0047, -0.0001, 0.0003}}, {"max_m", {0.0047, 0.0001, 0.0177}}};
  j["walls"] = {{{"name", "cell"}, {"type", "shear_cell"}, {"shape", "box"}, {"material", "steel"}, {"length_m", 0.01},
                 {"depth_m", 0.0005}, {"lower_height_m", 0.003}, {"upper_height_m", 0.003}, {"filling_height_m", 0.012}}};
  j["direct_shear"]["normal_stress_Pa"] = 5e3;
  j["direct_shear"]["shear_speed_m_s"] = 0.02;
  return j;
}

}  // namespace

TEST_CASE("Box shear cell walls: side plates, corners only inside the other box, edgeless rims", "[scene][shear]") {
  SceneSpec spec = read_scene_text(box_scene(0.5).dump(), "box.json");
  REQUIRE(spec.walls.size() == 10);  // plane strain: no front and back plates
  auto find = [&](const std::string& n) -> Wall& {
    for (Wall& w : spec.walls)
      if (w.name == n) return w;
    FAIL("no wall " << n);
    return spec.walls[0];
  };
  double dist;
  Vec3 n;
  Wall& upper_left = find("cell/upper_ring/left");
  Wall& lower_left = find("cell/lower_ring/left");
  Wall& lower_right = find("cell/lower_ring/right");
  REQUIRE(upper_left.distance({-0.004, 0, 0.004}, dist, n));  // inside, 1 mm from the plate
  CHECK(dist == Approx(0.001));
  CHECK(n.x == Approx(-1));
  CHECK_FALSE(upper_left.distance({-0.0055, 0, 0.004}, dist, n));  // beyond the plate: open outside
  // Not offset yet: a grain at the shear plane by the wall touches the upper plate's face only, not
  // also the lower plate's top edge (which would double its wall force).
  CHECK(upper_left.distance({-0.0048, 0, 0.0031}, dist, n));
  CHECK_FALSE(lower_left.distance({-0.0048, 0, 0.0031}, dist, n));
  // Offset by 1 mm (+x): the lower right plate's top edge lies inside the upper box and is a corner
  // for its grains; the lower left plate's top edge lies outside the upper box and is not.
  for (Wall* w : {&find("cell/upper_ring/left"), &find("cell/upper_ring/right"), &find("cell/upper_rim/left"),
                  &find("cell/upper_rim/right")})
    w->point.x += 0.001;
  update_wall_partners(spec.walls);
  REQUIRE(lower_right.distance({0.0053, 0, 0.0034}, dist, n));
  CHECK(dist == Approx(0.0005));
  CHECK(n.x == Approx(-0.6));
  CHECK(n.z == Approx(-0.8));
  CHECK_FALSE(lower_left.distance({-0.0048, 0, 0.0032}, dist, n));
  // The upper left plate's bottom edge (now at x = -4 mm) is a corner for the lower box's grains.
  REQUIRE(upper_left.distance({-0.0037, 0, 0.0026}, dist, n));
  CHECK(dist == Approx(0.0005));
  // Rims: an upper grain over the lower box's right edge rests on the lower rim; rims have no edges.
  const Wall& lower_rim = find("cell/lower_rim/right");
  REQUIRE(lower_rim.distance({0.0055, 0, 0.0033}, dist, n));
  CHECK(dist == Approx(0.0003));
  CHECK(n.z == Approx(-1));
  CHECK_FALSE(lower_rim.distance({0.0049, 0, 0.0033}, dist, n));  // over the opening: no edge contact
  const Wall& lid = find("cell/lid");
  CHECK(lid.point.z == Approx(0.018));
  CHECK(lid.radius == Approx(0.005));
}

TEST_CASE("Direct shear in the 2D box (plane strain): frictionless discs shear far more easily than mu = 0.5 discs, and a run resumed while shearing matches bit for bit",
          "[scene][shear]") {
  const RunOutcome smooth = run(box_scene(0.0), "box_mu0"), rough = run(box_scene(0.5), "box_mu5");
  WARN("2D box shear: tau/sigma at dl/L = 0.05: mu = 0: " << smooth.summary.at("stress_ratio_at_reading") << ", mu = 0.5: "
                                                           << rough.summary.at("stress_ratio_at_reading") << "; porosity (2D) "
                                                           << rough.summary.at("porosity_consolidated"));
  // Frictionless discs: tau/sigma about 0.1-0.25 from dilatancy alone; mu = 0.5 discs 0.35-0.7.
  check_friction_contrast(smooth, rough, 0.01);
  for (const RunOutcome* r : {&smooth, &rough}) {
    // The 2D porosity of a poured and consolidated polydisperse disc packing: 0.1-0.3.
    CHECK(r->summary.at("porosity_consolidated") > 0.1);
    CHECK(r->summary.at("porosity_consolidated") < 0.3);
  }
  // Stopped half-way through the shear phase (4) and resumed: the servo's and the shear's state
  // come back from the checkpoint, and the series is the uninterrupted one bit for bit.
  test::check_resumes_bit_for_bit(read_scene_text(box_scene(0.5).dump(), "box_mu5.json"), rough, 4,
                                  (std::filesystem::temp_directory_path() / "gp_shear_box_parts").string(), scene_types());
}
