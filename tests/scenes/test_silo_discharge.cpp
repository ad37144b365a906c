// Silo discharge (the DEM-tool paper's 2D silo; Beverloo's law for flat-bottomed 3D silos), in seconds: the
// plate walls a silo is made of (rectangles, an annulus round an orifice) touch grains as the plates
// and rims they are; in plane strain the grains stay in their plane; no grain leaves except through
// the orifice and the mass adds up; wall friction slows the grains by the wall; a run stopped during
// the discharge resumes to the same results; and the rate grows with the orifice as Beverloo's
// (D - k d)^2.5.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <omp.h>
#include <sstream>

#include "core/engine/Integrator.hpp"
#include "core/io/JsonReader.hpp"
#include "core/run/SceneRunner.hpp"
#include "scenes/SceneTypes.hpp"

using namespace gp;
namespace fs = std::filesystem;

namespace {

int column(const RunOutcome& r, const std::string& name) {
  for (std::size_t c = 0; c < r.columns.size(); ++c)
    if (r.columns[c] == name) return int(c);
  FAIL("no column " << name);
  return -1;
}

struct SiloRun {
  RunOutcome out;
  System sys;  // the final state
};

SiloRun run(const SceneSpec& spec, const std::string& name, long stop_at_step = -1) {
  omp_set_num_threads(1);  // 800 grains: one thread is faster than two
  BuiltScene b = build_scene(spec, make_scene_controller(spec));
  RunOptions opt;
  opt.out_dir = (fs::temp_directory_path() / ("gp_silo_" + name)).string();
  fs::remove_all(opt.out_dir);
  opt.quiet = true;
  opt.stop_at_step = stop_at_step;
  std::ostringstream log;
  SiloRun r{run_scene(spec, b, opt, log), std::move(b.sys)};
  INFO(log.str());
  if (stop_at_step < 0) REQUIRE(r.out.exit_code == 0);
  return r;
}

// A flat-bottomed cylindrical silo of 2 mm spheres with a circular orifice of diameter D.
json silo_3d(double D) {
  const double R = 0.011;
  return {{"scene", "silo_discharge"},
          {"materials", {{{"name", "glass"}, {"density_kg_m3", 2500}, {"young_Pa", 2e7}, {"poisson", 0.3}},
                         {{"name", "steel"}, {"density_kg_m3", 7800}, {"young_Pa", 2e11}, {"poisson", 0.3}}}},
          {"interactions", {{{"materials", {"glass", "glass"}}, {"restitution", 0.5}, {"sliding_friction", 0.5}},
                            {{"materials", {"glass", "steel"}}, {"restitution", 0.5}, {"sliding_friction", 0.3}}}},
          {"particles", {{"generator", "random_insertion"}, {"count", 1500}, {"material", "glass"}, {"seed", 3},
                         {"radius_m", {{"distribution", "uniform"}, {"min_m", 0.0009}, {"max_m", 0.0011}}},
                         {"region", {{"type", "cylinder"}, {"center_xy_m", {0, 0}}, {"radius_m", R - 0.0005}, {"z_min_m", 0.001},
                                     {"z_max_m", 0.075}}}}},
          {"walls", {{{"name", "silo"}, {"type", "cylinder"}, {"material", "steel"}, {"point_m", {0, 0, 0}}, {"axis", {0, 0, 1}},
                      {"radius_m", R}, {"axial_min_m", 0.0}, {"axial_max_m", 0.08}},
                     {{"name", "bottom"}, {"type", "disc"}, {"material", "steel"}, {"point_m", {0, 0, 0}}, {"normal", {0, 0, 1}},
                      {"radius_m", R}, {"inner_radius_m", D / 2}},
                     {{"name", "plug"}, {"type", "disc"}, {"material", "steel"}, {"point_m", {0, 0, 0}}, {"normal", {0, 0, 1}},
                      {"radius_m", D / 2 + 0.0005}}}},
          {"time_step", {{"fraction_of_critical", 1.0}}},
          {"silo_discharge", {{"orifice_plug", "plug"}, {"outlet_m", {0, 0, 0}}, {"orifice_m", D},
                              {"settle", {{"max_time_s", 0.6}, {"min_time_s", 0.2}, {"speed_m_s", 0.03}}},
                              {"max_time_s", 2.0}, {"stop_fraction", 0.45}, {"no_flow_time_s", 0.2}}},
          {"output", {{"series_interval_s", 0.005}}}};
}

}  // namespace

TEST_CASE("Plate walls: a rectangle's face is touched from the front and its rims from any side, an orifice's edge is a corner",
          "[scene][silo]") {
  Wall r;
  r.type = Wall::Type::Rectangle;
  r.point = {0, 0, 0};
  r.normal = {0, 0, 1};
  r.edge_axis = {1, 0, 0};
  r.side_axis = cross(r.normal, r.edge_axis);
  r.radius = 0.002;      // half-length along x
  r.half_width = 0.001;  // along y
  double dist;
  Vec3 n;
  REQUIRE(r.distance({0.001, 0.0005, 0.0003}, dist, n));  // over the face
  CHECK(dist == Approx(0.0003));
  CHECK(n.z == Approx(-1));
  CHECK_FALSE(r.distance({0.001, 0, -0.0003}, dist, n));  // behind the face: passed through, not touched
  REQUIRE(r.distance({0.0023, 0, 0.0004}, dist, n));      // beyond the x rim: the rim's nearest point
  CHECK(dist == Approx(0.0005));
  CHECK(n.x == Approx(-0.6));
  CHECK(n.z == Approx(-0.8));
  REQUIRE(r.distance({0.0023, 0, -0.0004}, dist, n));  // the rim from below as well
  CHECK(dist == Approx(0.0005));
  CHECK(n.z == Approx(0.8));

  Wall a;  // an annulus round an orifice of radius 2 mm
  a.type = Wall::Type::Disc;
  a.point = {0, 0, 0};
  a.normal = {0, 0, 1};
  a.radius = 0.01;
  a.inner_radius = 0.002;
  a.inner_edge = true;
  REQUIRE(a.distance({0.003, 0, 0.0005}, dist, n));  // on the bottom
  CHECK(dist == Approx(0.0005));
  REQUIRE(a.distance({0.0017, 0, 0.0004}, dist, n));  // over the hole, by its edge
  CHECK(dist == Approx(0.0005));
  CHECK(n.x == Approx(0.6));
  CHECK(n.z == Approx(-0.8));
  a.inner_edge = false;  // a shear cell's rim: the opening has no corner
  CHECK_FALSE(a.distance({0.0017, 0, 0.0004}, dist, n));
}

TEST_CASE("2D silo (the DEM-tool paper): grains stay in their plane, leave only through the orifice, and wall friction slows those by the wall",
          "[scene][silo]") {
  const SiloRun lo = run(read_scene("scenes/silo/silo_2d_wall_friction_0.1.json"), "mu01");
  const SiloRun hi = run(read_scene("scenes/silo/silo_2d_wall_friction_0.7.json"), "mu07");
  for (const SiloRun* r : {&lo, &hi}) {
    const auto& s = r->out.summary;
    INFO("wall friction " << (r == &lo ? 0.1 : 0.7));
    // Mass: what left, what is left, and the grains still in the run add up to what went in.
    const double total = s.at("total_mass_kg");
    CHECK(s.at("discharged_mass_kg") + s.at("particles_in_silo_mass_kg") == Approx(total).epsilon(1e-12));
    double in_run = 0;
    for (std::size_t i = 0; i < r->sys.p.size(); ++i) in_run += r->sys.p.m[i];
    CHECK(double(r->sys.p.size()) + double(r->sys.particles_removed) == 800.0);
    CHECK(in_run <= total * (1 + 1e-12));
    CHECK(s.at("escaped_particles") == 0);
    CHECK(s.at("discharged_fraction") > 0.9);  // low grain friction: the silo empties
    // Discharged mass only grows.
    const int m = column(r->out, "discharged_mass_kg");
    for (std::size_t k = 1; k < r->out.rows.size(); ++k) REQUIRE(r->out.rows[k][m] >= r->out.rows[k - 1][m]);
    // Plane strain: every centre on y = 0, no velocity out of the plane, no spin but about y.
    for (std::size_t i = 0; i < r->sys.p.size(); ++i) {
      REQUIRE(r->sys.p.x[i].y == 0.0);
      REQUIRE(r->sys.p.v[i].y == 0.0);
      REQUIRE(r->sys.p.w[i].x == 0.0);
      REQUIRE(r->sys.p.w[i].z == 0.0);
    }
  }
  // Wall friction 0.7 leaves more grains standing still than 0.1 (the paper's direction; here no
  // large zone forms, see scenes/silo/README.md). The stagnant fraction, not the wall/centre speed
  // ratio: over four fills the ratio scatters from 0.33 to 0.78 at 0.1 and from 0.04 to 10.6 at 0.7,
  // while the stagnant fraction is 1.1-1.9 % at 0.1 and 2.8-3.9 % at 0.7 in every fill.
  const double s_lo = lo.out.summary.at("stagnant_fraction"), s_hi = hi.out.summary.at("stagnant_fraction");
  INFO("stagnant grains: " << s_lo << " (mu_w 0.1), " << s_hi << " (mu_w 0.7)");
  CHECK(s_hi > 1.4 * s_lo);
  CHECK(s_lo < 0.025);
}

TEST_CASE("A silo stopped during its discharge and resumed gives the uninterrupted run's results bit for bit", "[scene][silo][checkpoint]") {
  const SceneSpec spec = read_scene("scenes/silo/silo_2d_wall_friction_0.1.json");
  const SiloRun whole = run(spec, "whole");
  const long steps = long(whole.out.summary.at("steps"));
  // Half-way through the steps the silo has been open for a while: particles have left the run.
  const SiloRun part = run(spec, "parts", steps / 2);
  REQUIRE(part.out.exit_code == kExitStoppedAtStep);
  REQUIRE(part.sys.particles_removed > 50);
  RunOptions opt;
  opt.quiet = true;
  opt.checkpoint_every_s = -1;
  std::ostringstream log;
  const RunOutcome b = resume_run((fs::temp_directory_path() / "gp_silo_parts").string(), opt, 1, scene_types(), log);
  INFO(log.str());
  REQUIRE(b.exit_code == 0);
  REQUIRE(b.rows.size() == whole.out.rows.size());
  for (std::size_t r = 0; r < b.rows.size(); ++r)
    for (std::size_t c = 0; c < b.rows[r].size(); ++c) {
      const double x = b.rows[r][c], y = whole.out.rows[r][c];
      if (std::isnan(x) && std::isnan(y)) continue;
      INFO("row " << r << ", " << b.columns[c]);
      REQUIRE(std::memcmp(&x, &y, sizeof x) == 0);
    }
  CHECK(b.summary.at("discharge_rate_kg_s") == whole.out.summary.at("discharge_rate_kg_s"));
}

TEST_CASE("Flat-bottomed 3D silo: the discharge rate grows as (D - 1.5 d)^2.5 with the orifice (Beverloo)", "[scene][silo]") {
  std::vector<double> lx, ly, C;
  for (double D : {0.008, 0.010, 0.012}) {
    const SceneSpec spec = read_scene_text(silo_3d(D).dump(), "beverloo.json");
    const SiloRun r = run(spec, "bev" + std::to_string(int(D * 1e3)));
    const auto& s = r.out.summary;
    INFO("D = " << D << ": W = " << s.at("discharge_rate_kg_s") << " kg/s, Beverloo " << s.at("beverloo_rate_kg_s"));
    CHECK(s.at("escaped_particles") == 0);
    REQUIRE(std::isfinite(s.at("discharge_rate_kg_s")));
    lx.push_back(std::log(D - 1.5 * s.at("mean_diameter_m")));
    ly.push_back(std::log(s.at("discharge_rate_kg_s")));
    // Beverloo's prefactor C = W / (rho_b sqrt(g) (D - 1.5 d)^2.5) of this orifice.
    C.push_back(s.at("discharge_rate_kg_s") / (s.at("bulk_density_kg_m3") * std::sqrt(9.81) * std::pow(D - 1.5 * s.at("mean_diameter_m"), 2.5)));
  }
  // Least-squares slope of ln W on ln(D - k d).
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) { mx += lx[k] / lx.size(); my += ly[k] / ly.size(); }
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) { sxy += (lx[k] - mx) * (ly[k] - my); sxx += (lx[k] - mx) * (lx[k] - mx); }
  const double n = sxy / sxx;
  const double c_mean = (C[0] + C[1] + C[2]) / 3;
  INFO("exponent " << n << ", C " << C[0] << ", " << C[1] << ", " << C[2] << " (mean " << c_mean << ")");
  // Measured: 2.217, and C = 0.666, 0.556, 0.578 (mean 0.600, 3.4 % over Beverloo's 0.58 for
  // spheres). With the Coulomb cap on the spring part only (before it covered the whole force) the
  // same runs gave 2.493 and C 0.612, 0.642, 0.600: a damped sliding contact carried up to twice
  // mu Fn. Three orifices fix the exponent poorly (5 % on the smallest or largest one moves it by 0.08), so it
  // is held to 2.5 +- 0.4 and the prefactor, which each orifice gives alone, to 20 %.
  CHECK(n == Approx(2.5).margin(0.4));
  CHECK(c_mean == Approx(0.58).epsilon(0.2));
}
