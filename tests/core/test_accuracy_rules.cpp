// The accuracy rules: the picker takes the cheapest measured setting within a budget (checked against
// a brute-force search over random tables), refuses budgets tighter than anything measured, and the
// scene reader applies the pick unless the scene sets a knob itself (which wins).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/run/AccuracyRules.hpp"
#include "core/io/JsonReader.hpp"
#include "core/run/SceneSpec.hpp"
#include "scenes/SceneTypes.hpp"

using namespace gp;

namespace {

const char* kTable = "tests/data/accuracy_rules_test.json";  // made-up rows A-G, see the file

json scene_with_budget(const json& budget) {
  std::ifstream in("scenes/die_pressing/loose_spheres.json");  // die pressing at 0.1 m/s
  REQUIRE(in);
  json j = json::parse(in);
  j.erase("time_step");
  j["accuracy"] = budget;
  j["accuracy"]["rules_file"] = "accuracy_rules_test.json";  // relative to the scene's folder
  return j;
}

SceneSpec read(const json& j) { return read_scene_text(j.dump(), "tests/data/budget.json"); }

std::string problems(const json& j) {
  try {
    read(j);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

AccuracyBudget budget(std::optional<double> stress, std::optional<double> density) {
  AccuracyBudget b;
  b.stress_rel_error = stress;
  b.density_rel_error = density;
  return b;
}

}  // namespace

TEST_CASE("The rule picker takes the cheapest measured setting within the budget", "[accuracy]") {
  const AccuracyRules r = read_accuracy_rules(kTable);
  REQUIRE(r.settings.size() == 7);
  // B (3 s): A is cheaper but 5 % off in stress, D is cheaper but 0.6 % off in density.
  AccuracyPick p = pick_accuracy_setting(r, budget(0.02, 0.005), 0.1, {});
  CHECK(p.within_budget);
  CHECK(p.setting.wall_s == 3);
  CHECK(p.setting.mass_scaling_factor == 100);
  // Without a density bound D is the cheapest within 2 %.
  CHECK(pick_accuracy_setting(r, budget(0.02, std::nullopt), 0.1, {}).setting.wall_s == 2.5);
  // A looser bound admits A.
  CHECK(pick_accuracy_setting(r, budget(0.1, std::nullopt), 0.1, {}).setting.wall_s == 1);
  // A scene slower than every row but one uses the nearest faster speed, and says so.
  p = pick_accuracy_setting(r, budget(0.05, std::nullopt), 0.3, {});
  CHECK(p.measured_speed_m_s == 0.5);
  REQUIRE(p.notes.size() == 1);
  CHECK(p.notes[0].find("0.3 m/s was not measured") != std::string::npos);
}

TEST_CASE("The rule picker agrees with a brute-force search over random tables", "[accuracy]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int picked = 0, refused = 0;
  for (int trial = 0; trial < 300; ++trial) {
    AccuracyRules r;
    r.file = "random";
    const int n = 1 + int(u(rng) * 12);
    for (int k = 0; k < n; ++k) {
      AccuracySetting s;
      s.mass_scaling_factor = 1 + int(u(rng) * 4);
      s.punch_speed_m_s = u(rng) < 0.7 ? 0.2 : 1.0;
      s.stress_rel_error = std::pow(10, -3 + 2 * u(rng));
      s.density_rel_error = std::pow(10, -4 + 2 * u(rng));
      s.wall_s = 1 + 100 * u(rng);
      r.settings.push_back(s);
    }
    const AccuracyBudget b = budget(std::pow(10, -3 + 2 * u(rng)), std::pow(10, -4 + 2 * u(rng)));
    const double v = u(rng) < 0.5 ? 0.2 : 0.5;  // 0.5: the rows at 1 m/s
    double level = 1e9;
    for (const auto& s : r.settings)
      if (s.punch_speed_m_s >= v) level = std::min(level, s.punch_speed_m_s);
    const AccuracySetting* best = nullptr;
    for (const auto& s : r.settings)
      if (s.punch_speed_m_s == level && s.stress_rel_error <= *b.stress_rel_error && s.density_rel_error <= *b.density_rel_error &&
          (!best || s.wall_s < best->wall_s))
        best = &s;
    if (best) {
      const AccuracyPick p = pick_accuracy_setting(r, b, v, {});
      CHECK(p.setting.wall_s == best->wall_s);
      CHECK(p.setting.stress_rel_error == best->stress_rel_error);
      ++picked;
    } else {
      CHECK_THROWS_AS(pick_accuracy_setting(r, b, v, {}), AccuracyError);
      ++refused;
    }
  }
  CHECK(picked > 30);  // both branches were exercised
  CHECK(refused > 30);
}

TEST_CASE("The rule picker refuses budgets tighter than anything measured, naming the field and the range", "[accuracy]") {
  const AccuracyRules r = read_accuracy_rules(kTable);
  try {
    pick_accuracy_setting(r, budget(0.0005, std::nullopt), 0.1, {});
    FAIL("no error");
  } catch (const AccuracyError& e) {
    CHECK(e.field == "stress_rel_error");
    CHECK(std::string(e.what()).find("allowed: a number >= 0.0009 (the smallest measured)") != std::string::npos);
  }
  try {
    pick_accuracy_setting(r, budget(std::nullopt, 0.00005), 0.1, {});
    FAIL("no error");
  } catch (const AccuracyError& e) {
    CHECK(e.field == "density_rel_error");
    CHECK(std::string(e.what()).find("allowed: a number >= 0.0001") != std::string::npos);
  }
  try {  // each bound alone is met (G, E), both together are not: E's stress error is what it takes
    pick_accuracy_setting(r, budget(0.00095, 0.0002), 0.1, {});
    FAIL("no error");
  } catch (const AccuracyError& e) {
    CHECK(e.field == "stress_rel_error");
    CHECK(std::string(e.what()).find("allowed with that density bound: a number >= 0.001") != std::string::npos);
  }
  CHECK_THROWS_WITH(pick_accuracy_setting(r, budget(0.1, std::nullopt), 2.0, {}),
                    Catch::Contains("no setting was measured at a punch speed of 2 m/s or faster"));
}

TEST_CASE("The scene reader applies the pick, and an explicit setting wins over the budget", "[accuracy][scene]") {
  // No time step, mass scaling or skin in the scene: all three come from row B.
  SceneSpec s = read(scene_with_budget({{"stress_rel_error", 0.02}, {"density_rel_error", 0.005}}));
  REQUIRE(s.accuracy);
  CHECK(s.mass_scale == 100);
  CHECK(s.dt_fraction == 0.5);
  CHECK(s.skin_fraction == 0.3);
  CHECK(s.accuracy->applied.size() == 3);
  CHECK(s.accuracy->explicit_.empty());

  // An explicit mass scaling factor wins: the pick is made among the rows that have it (C).
  json j = scene_with_budget({{"stress_rel_error", 0.02}, {"density_rel_error", 0.005}});
  j["mass_scaling"] = {{"factor", 25}};
  s = read(j);
  CHECK(s.mass_scale == 25);
  CHECK(s.dt_fraction == 0.3);
  CHECK(s.accuracy->pick.within_budget);
  REQUIRE(s.accuracy->explicit_.size() == 1);
  CHECK(s.accuracy->explicit_[0] == "/mass_scaling/factor = 25");

  // An explicit setting outside the budget still wins, and the pick says so.
  j["mass_scaling"] = {{"factor", 1000}};
  s = read(j);
  CHECK(s.mass_scale == 1000);
  CHECK_FALSE(s.accuracy->pick.within_budget);
  CHECK(s.accuracy->pick.setting.stress_rel_error == 0.05);

  // An explicit time step is kept; the other knobs come from the cheapest row with it.
  j = scene_with_budget({{"stress_rel_error", 0.02}});
  j["time_step"] = {{"fraction_of_critical", 0.3}};
  s = read(j);
  CHECK(s.dt_fraction == 0.3);
  CHECK(s.mass_scale == 100);  // D
  CHECK(s.skin_fraction == 0.4);
}

TEST_CASE("Bad accuracy budgets are refused with the file, the field and the allowed range", "[accuracy][scene]") {
  CHECK(problems(scene_with_budget({{"stress_rel_error", -0.1}})).find(
            "tests/data/budget.json: /accuracy/stress_rel_error: found -0.1, allowed: a number > 0 and <= 1") != std::string::npos);
  CHECK(problems(scene_with_budget({{"stress_error", 0.02}})).find(
            "/accuracy/stress_error: unknown key (did you mean \"stress_rel_error\"?)") != std::string::npos);
  CHECK(problems(scene_with_budget({{"stress_rel_error", 1e-5}})).find(
            "/accuracy/stress_rel_error: found 1e-05, tighter than every measured setting") != std::string::npos);
  CHECK(problems(scene_with_budget(json::object())).find("/accuracy: give \"stress_rel_error\" and/or") != std::string::npos);
  json j = scene_with_budget({{"stress_rel_error", 0.02}});
  j["accuracy"]["rules_file"] = "missing_rules.json";
  CHECK(problems(j).find("/accuracy/rules_file: the rules file cannot be used") != std::string::npos);
  // Without a budget the time step stays required.
  j = scene_with_budget({{"stress_rel_error", 0.02}});
  j.erase("accuracy");
  CHECK(problems(j).find("/time_step: missing required") != std::string::npos);
}

TEST_CASE("The shipped rules meet the documented default budget with their cheapest setting", "[accuracy]") {
  const AccuracyRules r = read_accuracy_rules("data/accuracy_rules.json");
  REQUIRE(!r.settings.empty());
  const AccuracyPick p = pick_accuracy_setting(r, budget(0.02, 0.005), 0.2, {});
  CHECK(p.setting.stress_rel_error <= 0.02);
  CHECK(p.setting.density_rel_error <= 0.005);
  for (const auto& s : r.settings)
    if (s.punch_speed_m_s == 0.2 && s.stress_rel_error <= 0.02 && s.density_rel_error <= 0.005) CHECK(s.wall_s >= p.setting.wall_s);
}

TEST_CASE("check prints the predicted errors and cost, and a bad budget exits with code 2", "[accuracy][cli]") {
  const char* bin = std::getenv("GRANUPRESS_BIN");
  REQUIRE(bin);
  const auto dir = std::filesystem::temp_directory_path() / "gp_test_accuracy";
  std::filesystem::create_directories(dir);
  json j = scene_with_budget({{"stress_rel_error", 0.02}, {"density_rel_error", 0.005}});
  j["accuracy"]["rules_file"] = std::filesystem::absolute(kTable).string();
  const auto scene = dir / "budget.json";
  std::ofstream(scene) << j.dump(2);
  const std::string out = (dir / "msg.txt").string();
  auto text = [&] {
    std::ifstream m(out);
    std::stringstream ss;
    ss << m.rdbuf();
    return ss.str();
  };
  int rc = std::system((std::string(bin) + " check " + scene.string() + " > " + out + " 2>&1").c_str());
  CHECK(WEXITSTATUS(rc) == 0);
  const std::string ok = text();
  CHECK(ok.find("predicted: stress-strain error 1.5 % (over 15-60 % strain), green density error 0.4 %; cost 0.6 % of the finest setting's wall time") !=
        std::string::npos);
  CHECK(ok.find("set by the budget: /mass_scaling/factor = 100") != std::string::npos);
  // A rules file with a second window says that its errors are the larger of the two.
  {
    std::ifstream in(kTable);
    json rules = json::parse(in);
    rules["also_window"] = {0.15, 0.4};
    const auto table2 = dir / "rules_two_windows.json";
    std::ofstream(table2) << rules.dump(1);
    REQUIRE(read_accuracy_rules(table2.string()).also_hi == 0.4);
    json j2 = j;
    j2["accuracy"]["rules_file"] = table2.string();
    const auto scene2 = dir / "budget2.json";
    std::ofstream(scene2) << j2.dump(2);
    rc = std::system((std::string(bin) + " check " + scene2.string() + " > " + out + " 2>&1").c_str());
    CHECK(WEXITSTATUS(rc) == 0);
    CHECK(text().find("predicted: stress-strain error 1.5 % (over 15-60 % strain and over 15-40 %, the larger), green density") !=
          std::string::npos);
  }
  j["accuracy"]["density_rel_error"] = 1e-6;
  std::ofstream(scene) << j.dump(2);
  rc = std::system((std::string(bin) + " check " + scene.string() + " > " + out + " 2>&1").c_str());
  CHECK(WEXITSTATUS(rc) == 2);
  CHECK(text().find("budget.json: /accuracy/density_rel_error: found 1e-06, tighter than every measured setting") != std::string::npos);
}
