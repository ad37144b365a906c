// End to end through Dyssol: a surrogate exported from a generated sweep (SweepFixture.hpp) is
// pasted into a Dyssol script (inlet -> GranupressDiePress -> outlet), DyssolC runs it, and the
// unit's green density and porosity equal the surrogate's laws at the inlet's moisture, read back
// from surrogate.json and evaluated here independently (a and b linear in pressure). Built and
// registered only when Dyssol (DyssolC, libdyssol-dev) is installed: see tests/dyssol/CMakeLists.txt.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>

#include "core/io/JsonReader.hpp"
#include "core/analysis/Surrogate.hpp"
#include "tests/dyssol/SweepFixture.hpp"

using namespace gp;
namespace fs = std::filesystem;

namespace {

// Relative agreement asked of Dyssol's exported numbers (written with 17 digits): what is left is
// the rounding of the moisture through Dyssol's phase masses.
constexpr double kTolerance = 1e-10;

fs::path fresh_dir(const std::string& name) { return test::fresh_dir("gp_test_dyssol_", name); }

using test::read_text;

struct DyssolRun {
  std::string log;  // what DyssolC printed
  int exit_code = 0;
  std::map<std::string, std::vector<std::pair<double, double>>> state;  // unit state variables: (time, value)
  std::map<std::string, std::vector<double>> streams;                   // "STREAM_MASS Compacts" -> t v t v ...
};

// The flowsheet Feed (InletFlow) -> Press (GranupressDiePress) -> Product (OutletFlow). The
// granules are Sand (solid phase) with water (H2O, liquid phase): Dyssol's moist solid. phases:
// "t fs fl [t fs fl ...]", the solid and liquid mass fractions at each time. unit_lines: the
// exported fragment and any overrides.
DyssolRun run_dyssol(const fs::path& dir, const std::string& phases, const std::string& unit_lines) {
  fs::create_directories(dir);
  const fs::path script = dir / "script.txt", result = dir / "real.res", log = dir / "log.txt";
  std::ofstream f(script);
  f << "JOB\n"
    << "RESULT_FILE " << (dir / "result.dflw").string() << "\n"
    << "MODELS_PATH " << GP_DYSSOL_UNIT_DIR << "\n"
    << "MODELS_PATH " << GP_DYSSOL_STANDARD_UNITS << "\n"
    << "MATERIALS_DATABASE " << GP_DYSSOL_MATERIALS << "\n"
    << "EXPORT_FILE " << result.string() << "\n"
    << "EXPORT_PRECISION 17\n"
    << "SIMULATION_TIME 10\n"
    << "COMPOUNDS \"Sand\" \"H2O\"\n"
    << "PHASES \"Granules\" SOLID \"Water\" LIQUID\n"
    << "UNIT \"Feed\" \"InletFlow\"\n"
    << "UNIT \"Press\" \"GranupressDiePress\"\n"
    << "UNIT \"Product\" \"OutletFlow\"\n"
    << "STREAM \"Granules\" \"Feed\" \"InletMaterial\" \"Press\" \"In\"\n"
    << "STREAM \"Compacts\" \"Press\" \"Out\" \"Product\" \"In\"\n"
    << "HOLDUP_OVERALL \"Feed\" \"InputMaterial\" 0 0.5 300 101325\n"
    << "HOLDUP_PHASES \"Feed\" \"InputMaterial\" " << phases << "\n"
    << "HOLDUP_COMPOUNDS \"Feed\" \"InputMaterial\" SOLID 1 0\n"
    << "HOLDUP_COMPOUNDS \"Feed\" \"InputMaterial\" LIQUID 0 1\n"
    << unit_lines << "\n"
    << "EXPORT_STREAM_MASS \"Granules\"\n"
    << "EXPORT_STREAM_MASS \"Compacts\"\n"
    << "EXPORT_STREAM_PHASES_FRACTIONS \"Compacts\"\n";
  for (const char* v : {"Green density wet [kg/m3]", "Porosity [%]", "Moisture wet basis [wt.%]",
                        "Moisture dry basis [kg/kg]", "Pressing pressure [Pa]"})
    f << "EXPORT_UNIT_STATE_VARIABLE \"Press\" \"" << v << "\"\n";
  f.close();
  fs::remove(result);
  const std::string cmd = std::string(GP_DYSSOLC) + " --script=" + script.string() + " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  DyssolRun r;
  r.log = read_text(log);
  INFO("DyssolC output:\n" << r.log);
  r.exit_code = rc;  // 0 even when a unit raised an error: the log tells
  std::istringstream res(read_text(result));
  for (std::string line; std::getline(res, line);) {
    std::istringstream s(line);
    std::string tag, name;
    s >> tag >> std::quoted(name);
    std::vector<double> v;
    for (double x; s >> x;) v.push_back(x);
    if (tag == "UNIT_STATE_VAR")
      for (std::size_t i = 0; i + 1 < v.size(); i += 2) r.state[name].push_back({v[i], v[i + 1]});
    else
      r.streams[tag + " " + name] = v;
  }
  return r;
}

// y = a exp(b w) at pressure P from surrogate.json, a and b linear in P between tabulated pressures.
double law_from_json(const json& quantity, double P, double w) {
  const json& fits = quantity.at("fits");
  std::size_t hi = 1;
  while (hi + 1 < fits.size() && fits[hi].at("pressure_Pa").get<double>() < P) ++hi;
  const json &lo_fit = fits[hi - 1], &hi_fit = fits[hi];
  const double P0 = lo_fit.at("pressure_Pa"), P1 = hi_fit.at("pressure_Pa");
  const double t = (P - P0) / (P1 - P0);
  const double a = lo_fit.at("a").get<double>() + t * (hi_fit.at("a").get<double>() - lo_fit.at("a").get<double>());
  const double b = lo_fit.at("b").get<double>() + t * (hi_fit.at("b").get<double>() - lo_fit.at("b").get<double>());
  return a * std::exp(b * w);
}

// The exported surrogate, through the granupress command when the test knows it (GRANUPRESS_BIN),
// else through the library function the command calls.
fs::path export_fixture_surrogate(const fs::path& dir) {
  const fs::path sweep = dir / "sweep.h5", out = dir / "surrogate";
  test::write_sweep_fixture(sweep.string(), test::standard_fixture(0.004));
  const char* bin = std::getenv("GRANUPRESS_BIN");
  if (bin && fs::exists(bin)) {
    const std::string cmd = std::string(bin) + " export-surrogate " + sweep.string() + " --out " + out.string() +
                            " > " + (dir / "export.txt").string() + " 2>&1";
    INFO(cmd);
    REQUIRE(std::system(cmd.c_str()) == 0);
  } else {
    SurrogateOptions opt;
    opt.sweep_file = sweep.string();
    opt.out_dir = out.string();
    std::ofstream log(dir / "export.txt");
    export_surrogate(opt, log);
  }
  return out;
}

}  // namespace

TEST_CASE("Dyssol: DyssolC presses moist granules with an exported surrogate and gets its laws back", "[dyssol]") {
  const fs::path dir = fresh_dir("press");
  const fs::path out = export_fixture_surrogate(dir);
  const json j = json::parse(read_text(out / "surrogate.json"));
  const std::string fragment = read_text(out / "dyssol_unit_parameters.txt");

  // 9 wt.% water at t = 0 s and 12 wt.% at 10 s (wet basis: liquid over total mass); pressed at
  // 17.5 MPa (between the tabulated 15 and 20 MPa) at 0 s and 25 MPa at 10 s.
  const DyssolRun r = run_dyssol(dir / "run", "0 0.91 0.09 10 0.88 0.12",
                                 fragment + "UNIT_PARAMETER \"Press\" \"Pressing pressure\" 0 17.5e6 10 25e6\n");
  INFO("DyssolC output:\n" << r.log);
  CHECK(r.exit_code == 0);
  CHECK(r.log.find("Error!") == std::string::npos);
  CHECK(r.log.find("Warning!") == std::string::npos);
  const auto& density = r.state.at("Green density wet [kg/m3]");
  const auto& porosity = r.state.at("Porosity [%]");
  const auto& moisture = r.state.at("Moisture wet basis [wt.%]");
  REQUIRE(density.size() == 2);
  REQUIRE(porosity.size() == 2);
  const double P[] = {17.5e6, 25e6}, w[] = {9, 12};
  for (int i = 0; i < 2; ++i) {
    INFO("t = " << density[i].first << " s, P = " << P[i] << " Pa, w = " << w[i] << " wt.%");
    CHECK(moisture[i].second == Approx(w[i]).epsilon(kTolerance));
    CHECK(density[i].second == Approx(law_from_json(j.at("green_density_wet"), P[i], w[i])).epsilon(kTolerance));
    CHECK(porosity[i].second == Approx(law_from_json(j.at("porosity"), P[i], w[i])).epsilon(kTolerance));
    // ... and both near the fixture's true laws (the fit of noisy points: within 1 %).
    CHECK(density[i].second == Approx(test::fixture_density(P[i] / 1e6, w[i])).epsilon(0.01));
    CHECK(porosity[i].second == Approx(test::fixture_porosity_percent(P[i] / 1e6, w[i])).epsilon(0.01));
  }
  CHECK(r.state.at("Moisture dry basis [kg/kg]")[0].second == Approx(0.09 / 0.91).epsilon(kTolerance));
  CHECK(r.state.at("Pressing pressure [Pa]")[1].second == 25e6);
  // Pressing moves no mass: the compacts carry the granules' mass and moisture on.
  CHECK(r.streams.at("STREAM_MASS Compacts") == r.streams.at("STREAM_MASS Granules"));
  CHECK(r.streams.at("STREAM_PHASES Compacts") == std::vector<double>{0, 0.91, 0.09, 10, 0.88, 0.12});
  fs::remove_all(dir);
}

TEST_CASE("Dyssol: the unit refuses a pressure outside the surrogate or a short list, warns outside its moisture range",
          "[dyssol]") {
  const fs::path dir = fresh_dir("press_limits");
  const fs::path out = export_fixture_surrogate(dir);
  const json j = json::parse(read_text(out / "surrogate.json"));
  const std::string fragment = read_text(out / "dyssol_unit_parameters.txt");

  const DyssolRun high =
      run_dyssol(dir / "high", "0 0.91 0.09", fragment + "UNIT_PARAMETER \"Press\" \"Pressing pressure\" 0 30e6\n");
  CHECK_THAT(high.log, Catch::Contains("Error! GranupressDiePress: pressing pressure 30 MPa at t = 0 s is outside the "
                                       "surrogate's pressures, 5 MPa to 25 MPa"));

  const DyssolRun short_list =
      run_dyssol(dir / "short", "0 0.91 0.09", fragment + "UNIT_PARAMETER \"Press\" \"Density a\" 900\n");
  CHECK_THAT(short_list.log,
             Catch::Contains("Error! GranupressDiePress: the coefficient lists must have as many entries "
                             "as \"Tabulated pressures\" (5): density a 1,"));

  const DyssolRun wet = run_dyssol(dir / "wet", "0 0.75 0.25", fragment);
  CHECK_THAT(wet.log, Catch::Contains("Warning! GranupressDiePress: inlet moisture 25 wt.%") &&
                          Catch::Contains("outside the surrogate's range 2 to 16 wt.%"));
  REQUIRE_FALSE(wet.state.at("Green density wet [kg/m3]").empty());  // still evaluated (extrapolated)
  CHECK(wet.state.at("Green density wet [kg/m3]")[0].second ==
        Approx(law_from_json(j.at("green_density_wet"), 25e6, 25)).epsilon(kTolerance));
  fs::remove_all(dir);
}

TEST_CASE("Dyssol: without a surrogate the unit applies the paper's 25 MPa laws (the porcelain paper's Table 3)", "[dyssol]") {
  const fs::path dir = fresh_dir("press_paper");
  const DyssolRun r = run_dyssol(dir, "0 0.95 0.05", "");
  INFO("DyssolC output:\n" << r.log);
  CHECK(r.exit_code == 0);
  CHECK(r.log.find("Error!") == std::string::npos);
  CHECK(r.state.at("Green density wet [kg/m3]")[0].second == Approx(1692 * std::exp(0.02107 * 5)).epsilon(kTolerance));
  CHECK(r.state.at("Porosity [%]")[0].second == Approx(39.11 * std::exp(-0.06025 * 5)).epsilon(kTolerance));
  fs::remove_all(dir);
}

TEST_CASE("Dyssol: DyssolC presses with the shipped bulk-bed surrogate and gets its laws back", "[dyssol][shipped]") {
  // The surrogate users take into their flowsheets (data/porcelain/bulk_bed_surrogate/, exported
  // from the bulk bed's moisture sweep): 2 wt.% at 25 MPa, then 8 wt.% at 15 MPa.
  const fs::path shipped = "data/porcelain/bulk_bed_surrogate";
  const json j = json::parse(read_text(shipped / "surrogate.json"));
  const std::string fragment = read_text(shipped / "dyssol_unit_parameters.txt");
  const fs::path dir = fresh_dir("press_shipped");
  const DyssolRun r = run_dyssol(dir / "run", "0 0.98 0.02 10 0.92 0.08",
                                 fragment + "UNIT_PARAMETER \"Press\" \"Pressing pressure\" 0 25e6 10 15e6\n");
  INFO("DyssolC output:\n" << r.log);
  CHECK(r.log.find("Error!") == std::string::npos);
  CHECK(r.log.find("Warning!") == std::string::npos);
  const auto& density = r.state.at("Green density wet [kg/m3]");
  const auto& porosity = r.state.at("Porosity [%]");
  REQUIRE(density.size() == 2);
  const double P[] = {25e6, 15e6}, w[] = {2, 8};
  for (int i = 0; i < 2; ++i) {
    INFO("P = " << P[i] << " Pa, w = " << w[i] << " wt.%");
    CHECK(density[i].second == Approx(law_from_json(j.at("green_density_wet"), P[i], w[i])).epsilon(kTolerance));
    CHECK(porosity[i].second == Approx(law_from_json(j.at("porosity"), P[i], w[i])).epsilon(kTolerance));
  }
  fs::remove_all(dir);
}
