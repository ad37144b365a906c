// export-surrogate on generated sweep files with known laws (SweepFixture.hpp): the laws come back
// at every tabulated pressure, failed runs are left out, the pressures stay within what every run
// reached, the files say the same numbers (JSON, Dyssol fragment, CSV, C header compiled and run),
// the Dyssol unit's evaluator (models/dyssol/PressingLaw.hpp) agrees, and bad inputs give an error
// naming the file and the problem.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/JsonReader.hpp"
#include "core/analysis/Surrogate.hpp"
#include "core/study/Sweep.hpp"
#include "models/dyssol/PressingLaw.hpp"
#include "tests/dyssol/SweepFixture.hpp"

using namespace gp;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) { return test::fresh_dir("gp_test_surrogate_", name); }

using test::read_text;

// The message of the SceneError that export_surrogate throws ("" when it does not throw one).
std::string export_error(const SurrogateOptions& opt) {
  std::ostringstream out;
  try {
    export_surrogate(opt, out);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

SurrogateOptions options_for(const fs::path& sweep, const fs::path& out) {
  SurrogateOptions o;
  o.sweep_file = sweep.string();
  o.out_dir = out.string();
  return o;
}

}  // namespace

TEST_CASE("Surrogate: the known laws come back at each default pressure, failed runs are left out", "[surrogate]") {
  const fs::path dir = fresh_dir("known");
  const fs::path sweep = dir / "sweep.h5";
  test::write_sweep_fixture(sweep.string(), test::standard_fixture());
  const SurrogateOptions opt = options_for(sweep, dir / "out");
  const Surrogate s = build_surrogate(opt);

  REQUIRE(s.pressures_Pa == std::vector<double>{5e6, 10e6, 15e6, 20e6, 25e6});
  REQUIRE(s.points.size() == 6);
  REQUIRE(s.skipped_runs == std::vector<int>{6});  // the failed run stopped at 8 MPa and does not limit the pressures
  CHECK(s.moisture_min_percent == 2);
  CHECK(s.moisture_max_percent == 16);
  CHECK(s.lowest_peak_stress_Pa == Approx(30e6));
  CHECK(s.base_scene_hash == "fnv1a64:" + fnv1a64_hex(test::standard_fixture().base_scene_text));
  CHECK(s.granupress_version == "0.0.0-fixture");
  CHECK(s.git_commit == "fixture");
  CHECK(s.other_parameters.empty());
  for (std::size_t i = 0; i < s.pressures_Pa.size(); ++i) {
    const double P = s.pressures_Pa[i] / 1e6;
    INFO("pressure " << P << " MPa");
    CHECK(s.density_fits[i].a == Approx(700 + 10 * P).epsilon(1e-8));
    CHECK(s.density_fits[i].b == Approx(0.01 + 0.0002 * P).epsilon(1e-7));
    CHECK(s.porosity_fits[i].a == Approx(75 - 0.5 * P).epsilon(1e-8));
    CHECK(s.porosity_fits[i].b == Approx(-0.004 - 0.0001 * P).epsilon(1e-7));
    CHECK(s.density_fits[i].r2 == Approx(1).margin(1e-12));
    CHECK(s.density_fits[i].n == 6);
    CHECK(s.density_fits[i].dof == 4);
  }
  // The withdrawal rows (stress falling, density frozen at the peak) are not read.
  CHECK(s.points[0].density_wet_kg_m3[0] == Approx(test::fixture_density(5, 2)).epsilon(1e-14));
  fs::remove_all(dir);
}

TEST_CASE("Surrogate: a pressure between the series' rows is interpolated linearly at its first crossing",
          "[surrogate]") {
  const fs::path dir = fresh_dir("interpolate");
  const fs::path sweep = dir / "sweep.h5";
  test::write_sweep_fixture(sweep.string(), test::standard_fixture());
  SurrogateOptions opt = options_for(sweep, dir / "out");
  opt.pressures_Pa = {12.2e6};  // rows at 12.0 and 12.5 MPa
  const Surrogate s = build_surrogate(opt);
  const double t = (12.2 - 12.0) / 0.5;
  for (const auto& p : s.points) {
    const double w = p.moisture_percent;
    CHECK(p.density_wet_kg_m3[0] ==
          Approx(test::fixture_density(12.0, w) + t * (test::fixture_density(12.5, w) - test::fixture_density(12.0, w)))
              .epsilon(1e-13));
    CHECK(100 * p.porosity[0] ==
          Approx(test::fixture_porosity_percent(12.0, w) +
                 t * (test::fixture_porosity_percent(12.5, w) - test::fixture_porosity_percent(12.0, w)))
              .epsilon(1e-13));
  }
  fs::remove_all(dir);
}

TEST_CASE("Surrogate: the default pressures stop at what every run reached, a pressure beyond is refused",
          "[surrogate]") {
  const fs::path dir = fresh_dir("peak");
  const fs::path sweep = dir / "sweep.h5";
  test::FixtureOptions fx = test::standard_fixture();
  fx.runs[2].peak_MPa = 18;  // run 2 stops at 18 MPa
  test::write_sweep_fixture(sweep.string(), fx);
  SurrogateOptions opt = options_for(sweep, dir / "out");
  const Surrogate s = build_surrogate(opt);
  CHECK(s.pressures_Pa == std::vector<double>{5e6, 10e6, 15e6});
  CHECK(s.lowest_peak_run == 2);

  opt.pressures_Pa = {20e6, 10e6};
  const std::string e = export_error(opt);
  CHECK_THAT(e, Catch::Contains(sweep.string()) &&
                    Catch::Contains("pressure 20 MPa was not reached by run(s) 2 (peak 18 MPa)"));
  fs::remove_all(dir);
}

TEST_CASE("Surrogate: the files carry the fitted numbers, and the C header and the Dyssol evaluator agree",
          "[surrogate]") {
  const fs::path dir = fresh_dir("files");
  const fs::path sweep = dir / "sweep.h5";
  test::write_sweep_fixture(sweep.string(), test::standard_fixture(0.004));  // some scatter: non-zero errors
  SurrogateOptions opt = options_for(sweep, dir / "out");
  opt.dyssol_unit_name = "Die press";
  std::ostringstream log;
  export_surrogate(opt, log);
  const Surrogate s = build_surrogate(opt);
  CHECK_THAT(log.str(),
             Catch::Contains("6 successful runs (1 failed, left out)") && Catch::Contains("25 MPa: green density"));

  // surrogate.json
  const json j = json::parse(read_text(dir / "out/surrogate.json"));
  CHECK(j.at("moisture").at("valid_min_percent") == 2.0);
  CHECK(j.at("moisture").at("valid_max_percent") == 16.0);
  CHECK(j.at("pressure").at("tabulated_Pa").size() == 5);
  CHECK(j.at("points").size() == 6);
  CHECK(j.at("skipped_runs") == json::array({6}));
  CHECK(j.at("source").at("base_scene_hash") == s.base_scene_hash);
  CHECK(j.at("source").at("git_commit") == "fixture");
  const json& d25 = j.at("green_density_wet").at("fits").at(4);
  CHECK(d25.at("pressure_Pa") == 25e6);
  CHECK(d25.at("a") == s.density_fits[4].a);  // written with every digit
  CHECK(d25.at("a_g_cm3") == Approx(s.density_fits[4].a / 1000));
  CHECK(d25.at("se_b") == s.density_fits[4].se_b);
  CHECK(d25.at("covariance").at(0).at(1) == s.density_fits[4].cov_ab);
  CHECK(d25.at("t") == s.density_fits[4].t);
  CHECK(s.density_fits[4].se_a > 0);
  CHECK(j.at("porosity").at("fits").at(4).at("b") == s.porosity_fits[4].b);
  CHECK(j.at("porosity").at("unit") == "%");

  // The Dyssol fragment: one line per parameter, values that read back to the same doubles.
  const std::string fragment = read_text(dir / "out/dyssol_unit_parameters.txt");
  std::istringstream lines(fragment);
  std::string line;
  std::map<std::string, std::vector<double>> params;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '$') continue;
    REQUIRE(line.rfind("UNIT_PARAMETER \"Die press\" \"", 0) == 0);
    const std::size_t q1 = line.find('"', 27), q2 = line.find('"', q1 + 1);
    std::istringstream values(line.substr(q2 + 1));
    std::vector<double> v;
    for (double x; values >> x;) v.push_back(x);
    params[line.substr(q1 + 1, q2 - q1 - 1)] = v;
  }
  dyssol::PressingTable table;
  table.pressure_Pa = params.at("Tabulated pressures");
  table.density_a_kg_m3 = params.at("Density a");
  table.density_b_per_percent = params.at("Density b");
  table.porosity_a_percent = params.at("Porosity a");
  table.porosity_b_per_percent = params.at("Porosity b");
  REQUIRE(table.problem().empty());
  CHECK(table.pressure_Pa == s.pressures_Pa);
  CHECK(table.density_a_kg_m3[4] == s.density_fits[4].a);
  CHECK(table.porosity_b_per_percent[0] == s.porosity_fits[0].b);
  CHECK(params.at("Moisture min") == std::vector<double>{2});
  CHECK(params.at("Moisture max") == std::vector<double>{16});
  CHECK(params.at("Pressing pressure") == std::vector<double>{0, 25e6});

  // The evaluator: the fits at tabulated pressures, a and b linear in pressure between them.
  dyssol::ExpLaw dl, pl;
  table.laws_at(25e6, dl, pl);
  CHECK(dl(9) == Approx(s.density_fits[4].predict(9)).epsilon(1e-14));
  CHECK(pl(9) == Approx(s.porosity_fits[4].predict(9)).epsilon(1e-14));
  table.laws_at(17.5e6, dl, pl);
  CHECK(dl.a == Approx(0.5 * (s.density_fits[2].a + s.density_fits[3].a)).epsilon(1e-14));
  CHECK(pl.b == Approx(0.5 * (s.porosity_fits[2].b + s.porosity_fits[3].b)).epsilon(1e-14));
  CHECK(table.covers(5e6));
  CHECK_FALSE(table.covers(4.9e6));
  CHECK_FALSE(table.covers(25.1e6));

  // surrogate.csv: a header and a row per pressure and run.
  std::istringstream csv(read_text(dir / "out/surrogate.csv"));
  std::getline(csv, line);
  CHECK(line.rfind(
            "pressure_Pa,run,moisture_wet_percent,moisture_dry_basis_kg_kg,green_density_wet_kg_m3,porosity_percent,",
            0) == 0);
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  CHECK(rows == 5 * 6);

  // surrogate.h, compiled as C and run at 17.5 MPa and 9 wt.%, and outside the range.
  const fs::path prog = dir / "eval.c", exe = dir / "eval", res = dir / "eval.txt";
  std::ofstream(prog)
      << "#include <stdio.h>\n#include \"surrogate.h\"\nint main(void) {\n"
         "  double d = 0, p = 0;\n  int r = gp_surrogate_evaluate(17.5e6, 9, &d, &p);\n"
         "  int r_out = gp_surrogate_evaluate(30e6, 9, &d, &p), r_wet = gp_surrogate_evaluate(25e6, 20, &d, &p);\n"
         "  gp_surrogate_evaluate(17.5e6, 9, &d, &p);\n"
         "  printf(\"%d %d %d %.17g %.17g\\n\", r, r_out, r_wet, d, p);\n  return 0;\n}\n";
  const std::string cmd = std::string(GP_C_COMPILER) + " -std=c99 -Wall -Wextra -Werror -I" + (dir / "out").string() +
                          " " + prog.string() + " -o " + exe.string() + " -lm && " + exe.string() + " > " +
                          res.string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::istringstream r(read_text(res));
  int ok = 9, out_of_pressure = 9, out_of_moisture = 9;
  double d = 0, p = 0;
  r >> ok >> out_of_pressure >> out_of_moisture >> d >> p;
  CHECK(ok == 0);
  CHECK(out_of_pressure == -1);
  CHECK(out_of_moisture == 1);
  CHECK(d == Approx(dl(9)).epsilon(1e-14));
  CHECK(p == Approx(pl(9)).epsilon(1e-14));
  fs::remove_all(dir);
}

TEST_CASE("Surrogate: bad inputs give an error naming the file and the problem", "[surrogate]") {
  const fs::path dir = fresh_dir("bad");
  auto make = [&](const std::string& name, const test::FixtureOptions& fx) {
    const fs::path p = dir / name;
    test::write_sweep_fixture(p.string(), fx);
    return p;
  };
  const fs::path out = dir / "out";

  SECTION("missing file") {
    const std::string e = export_error(options_for(dir / "nothing.h5", out));
    CHECK_THAT(e, Catch::Contains((dir / "nothing.h5").string() + ": no such file"));
  }
  SECTION("not HDF5") {
    std::ofstream(dir / "text.h5") << "run,moisture\n1,2\n";
    CHECK_THAT(export_error(options_for(dir / "text.h5", out)), Catch::Contains("text.h5: not an HDF5 file"));
  }
  SECTION("an HDF5 file that is not a sweep") {
    const fs::path p = dir / "other.h5";
    H5Fclose(H5Fcreate(p.string().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    CHECK_THAT(export_error(options_for(p, out)), Catch::Contains("other.h5: not a sweep.h5 of `granupress sweep`"));
  }
  SECTION("no moisture column") {
    test::FixtureOptions fx = test::standard_fixture();
    fx.with_moisture_column = false;
    CHECK_THAT(export_error(options_for(make("nomoist.h5", fx), out)),
               Catch::Contains("nomoist.h5: /table has no column \"moisture_percent\""));
  }
  SECTION("no porosity series") {
    test::FixtureOptions fx = test::standard_fixture();
    fx.with_porosity_series = false;
    CHECK_THAT(export_error(options_for(make("noporo.h5", fx), out)),
               Catch::Contains("noporo.h5: /runs/0: no series \"porosity\""));
  }
  SECTION("fewer than 3 successful runs") {
    test::FixtureOptions fx;
    fx.runs = {{2, 0, 30}, {5, 3, 10}, {9, 0, 30}, {12, 2, 0}};
    CHECK_THAT(export_error(options_for(make("two.h5", fx), out)),
               Catch::Contains("two.h5: only 2 successful run(s) of 4") && Catch::Contains("at least 3"));
  }
  SECTION("a pressure no run reached, a non-positive pressure") {
    SurrogateOptions opt = options_for(make("std.h5", test::standard_fixture()), out);
    opt.pressures_Pa = {40e6};
    CHECK_THAT(export_error(opt),
               Catch::Contains("std.h5: pressure 40 MPa was not reached by run(s) 0 (peak 30 MPa), 1"));
    opt.pressures_Pa = {-5e6};
    CHECK_THAT(export_error(opt), Catch::Contains("std.h5: the pressures must be positive numbers (Pa), found -5e+06"));
  }
  SECTION("every run below the lowest default pressure") {
    test::FixtureOptions fx = test::standard_fixture();
    for (auto& r : fx.runs) r.peak_MPa = 4;
    CHECK_THAT(export_error(options_for(make("low.h5", fx), out)),
               Catch::Contains("low.h5: run 0 peaked at 4 MPa, below the lowest default pressure 5 MPa"));
  }
  SECTION("all runs at one moisture: the slope cannot be fitted") {
    test::FixtureOptions fx;
    fx.runs = {{5, 0, 30}, {5, 0, 30}, {5, 0, 30}};
    const std::string e = export_error(options_for(make("same.h5", fx), out));
    CHECK_THAT(e, Catch::Contains("same.h5: green density at 5 MPa: "));
  }
  SECTION("no output folder") {
    SurrogateOptions opt = options_for(make("std2.h5", test::standard_fixture()), out);
    opt.out_dir.clear();
    CHECK_THAT(export_error(opt), Catch::Contains("no output folder"));
  }
  fs::remove_all(dir);
}

TEST_CASE("Surrogate: FNV-1a 64 matches its published test vectors", "[surrogate]") {
  CHECK(fnv1a64_hex("") == "cbf29ce484222325");
  CHECK(fnv1a64_hex("a") == "af63dc4c8601ec8c");
  CHECK(fnv1a64_hex("foobar") == "85944171f73967e8");
}

TEST_CASE("Surrogate: the wet and dry moisture bases convert both ways", "[surrogate]") {
  CHECK(dyssol::wet_percent_from_dry_basis(0.1) == Approx(100 * 0.1 / 1.1));
  CHECK(dyssol::dry_basis_from_wet_percent(dyssol::wet_percent_from_dry_basis(0.25)) == Approx(0.25).epsilon(1e-15));
  CHECK(dyssol::dry_basis_from_wet_percent(16) == Approx(16.0 / 84.0));
}

TEST_CASE("Surrogate: the shipped bulk-bed surrogate was exported from the default scene as it is now, and its files agree",
          "[surrogate][shipped]") {
  // data/porcelain/bulk_bed_surrogate/ holds what `export-surrogate` wrote from the sweep of
  // scenes/porcelain/bulk_moisture_sweep.json. Its base scene's hash must be the hash of that
  // sweep's base scene as it resolves today: a change to the default scene or its model files
  // makes the shipped surrogate stale, and this test says so.
  const fs::path dir = "data/porcelain/bulk_bed_surrogate";
  const json j = json::parse(read_text(dir / "surrogate.json"));
  const SweepSpec sweep = read_sweep("scenes/porcelain/bulk_moisture_sweep.json");
  INFO("re-export it: granupress reproduce-laws --out out/laws && granupress export-surrogate out/laws/sweep.h5 --out " << dir.string());
  CHECK(j.at("source").at("base_scene_hash") == "fnv1a64:" + fnv1a64_hex(sweep.base_text));
  // The Dyssol fragment carries the JSON's coefficients, pressure by pressure.
  const std::string fragment = read_text(dir / "dyssol_unit_parameters.txt");
  auto list = [&](const std::string& name) {
    const std::string key = "\"" + name + "\" ";
    const std::size_t at = fragment.find(key);
    REQUIRE(at != std::string::npos);
    std::istringstream line(fragment.substr(at + key.size(), fragment.find('\n', at) - at - key.size()));
    std::vector<double> v;
    for (double x; line >> x;) v.push_back(x);
    return v;
  };
  const std::vector<double> P = list("Tabulated pressures"), da = list("Density a"), db = list("Density b"),
                            pa = list("Porosity a"), pb = list("Porosity b");
  const json& dfits = j.at("green_density_wet").at("fits");
  const json& pfits = j.at("porosity").at("fits");
  REQUIRE(P.size() == dfits.size());
  REQUIRE(P.size() >= 2);
  for (std::size_t i = 0; i < P.size(); ++i) {
    CHECK(P[i] == Approx(dfits[i].at("pressure_Pa").get<double>()).epsilon(1e-12));
    CHECK(da[i] == Approx(dfits[i].at("a").get<double>()).epsilon(1e-12));
    CHECK(db[i] == Approx(dfits[i].at("b").get<double>()).epsilon(1e-12));
    CHECK(pa[i] == Approx(pfits[i].at("a").get<double>()).epsilon(1e-12));
    CHECK(pb[i] == Approx(pfits[i].at("b").get<double>()).epsilon(1e-12));
  }
  // It spans what the issue asks: 5-25 MPa and 1.5-16 wt.%.
  CHECK(P.front() == 5e6);
  CHECK(P.back() == 25e6);
  CHECK(j.at("moisture").at("valid_min_percent") == 1.5);
  CHECK(j.at("moisture").at("valid_max_percent") == 16.0);
}
