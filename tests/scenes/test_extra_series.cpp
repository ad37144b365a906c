// Series columns every scene type can add: wall forces and tracked particles, on a generic impact
// scene built from a particle file with an initial velocity (what a verification scene needs).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/JsonReader.hpp"
#include "core/SceneRunner.hpp"
#include "scenes/SceneTypes.hpp"

using namespace gp;

namespace {

// The series.csv of a run as columns by name.
std::map<std::string, std::vector<double>> read_series(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::string c;
    for (std::size_t k = 0; k < names.size() && std::getline(r, c, ','); ++k) cols[names[k]].push_back(std::stod(c));
  }
  return cols;
}

}  // namespace

TEST_CASE("A generic impact scene records the plane's normal and tangential force and the tracked sphere's rebound",
          "[scene][series][impact]") {
  const auto dir = std::filesystem::temp_directory_path() / "gp_extra_series";
  std::filesystem::create_directories(dir);
  // A glass sphere (R 1 mm) a hair above a rigid plane, at 0.5 m/s down and 2 m/s along it.
  {
    std::ofstream p(dir / "sphere.csv");
    p << "x_m,y_m,z_m,radius_m,vx_m_s,vz_m_s\n0,0,0.001000001,0.001,2.0,-0.5\n";
  }
  const json scene = {
      {"scene", "generic"},
      {"materials", {{{"name", "glass"}, {"density_kg_m3", 2500}, {"young_Pa", 6.3e10}, {"poisson", 0.22}},
                     {{"name", "rigid"}, {"density_kg_m3", 7800}, {"young_Pa", 2e11}, {"poisson", 0.3}, {"rigid", true}}}},
      {"interactions", {{{"materials", {"glass", "glass"}}, {"restitution", 0.9}, {"sliding_friction", 0.3}},
                        {{"materials", {"glass", "rigid"}}, {"restitution", 0.9}, {"sliding_friction", 0.3}}}},
      {"gravity_m_s2", {0, 0, 0}},
      {"particles", {{"file", "sphere.csv"}, {"material", "glass"}}},
      {"walls", {{{"name", "plane"}, {"type", "plane"}, {"material", "rigid"}, {"point_m", {0, 0, 0}}, {"normal", {0, 0, 1}}}}},
      {"time_step", {{"dt_s", 2e-8}}},
      {"stop", {{"time_s", 2e-5}}},
      {"output", {{"series_interval_s", 2e-8}, {"wall_forces", true}, {"track_particles", {0}}}}};
  const std::string file = (dir / "impact.json").string();
  const SceneSpec spec = read_scene_text(scene.dump(), file);
  BuiltScene b = build_scene(spec, make_scene_controller(spec));
  RunOptions opt;
  opt.out_dir = (dir / "out").string();
  opt.quiet = true;
  std::ostringstream log;
  const RunOutcome r = run_scene(spec, b, opt, log);
  INFO(log.str());
  REQUIRE(r.exit_code == 0);
  auto s = read_series(opt.out_dir + "/series.csv");
  REQUIRE(s.count("wall_plane_normal_force_N"));
  REQUIRE(s.count("wall_plane_tangential_force_N"));
  REQUIRE(s.count("particle_0_vz_m_s"));
  // The sphere rebounds at e vn, and the plane's normal force rises from zero and falls back to it.
  CHECK(s["particle_0_vz_m_s"].back() == Approx(0.9 * 0.5).epsilon(0.01));
  CHECK(s["particle_0_vx_m_s"].front() == 2.0);
  double peak = 0, worst_ratio = 0;
  for (std::size_t k = 0; k < s["wall_plane_normal_force_N"].size(); ++k) {
    const double fn = s["wall_plane_normal_force_N"][k], ft = s["wall_plane_tangential_force_N"][k];
    peak = std::max(peak, fn);
    if (fn > 0) worst_ratio = std::max(worst_ratio, ft / (0.3 * fn));
    CHECK(std::abs(s["wall_plane_fz_N"][k] + fn) <= 1e-9 * std::max(1.0, fn));  // the sphere pushes the plane down
  }
  // Hertz peak force of a sphere on a rigid plane at 0.5 m/s (undamped closed form; e = 0.9 lowers it a little).
  const double E = 6.3e10 / (1 - 0.22 * 0.22), R = 1e-3, m = 2500 * 4.0 / 3.0 * 3.14159265358979323846 * R * R * R;
  const double fmax = std::pow(4.0 / 3.0 * E * std::sqrt(R), 0.4) * std::pow(1.25 * m * 0.25, 0.6);
  INFO("peak normal force " << peak << " N, undamped Hertz " << fmax << " N; largest Ft / (mu Fn) " << worst_ratio);
  CHECK(peak < fmax);
  CHECK(peak > 0.9 * fmax);
  CHECK(worst_ratio <= 1 + 1e-9);  // Coulomb on the whole force, as the wall records it
  CHECK(worst_ratio > 0.99);       // and it slid: gross sliding at 2 m/s along, 0.5 m/s down
  // A tracked id that is not a particle is refused, naming the key.
  json bad = scene;
  bad["output"]["track_particles"] = {7};
  const SceneSpec bs = read_scene_text(bad.dump(), file);
  BuiltScene bb = build_scene(bs, make_scene_controller(bs));
  RunOptions o2 = opt;
  o2.out_dir = (dir / "out_bad").string();
  std::ostringstream log2;
  CHECK_THROWS_WITH(run_scene(bs, bb, o2, log2), Catch::Contains("/output/track_particles: found particle id 7"));
}
