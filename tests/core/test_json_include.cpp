// Shared tables by reference (core/io/JsonInclude.*, scenes/README.md#includes): every shipped scene
// that includes data/porcelain/ resolves to the porcelain paper's tables; includes nest relative to
// the including file and take JSON pointers; the resolved text is self-contained (what results and
// checkpoints keep); sweeps and calibrations resolve their base scene before their pointers are
// checked; a missing file, bad syntax, a pointer that is not in the file, a cycle and nesting deeper
// than 8 are refused naming the including file, the pointer of the include and the resolved path.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "PorcelainTable3.hpp"
#include "core/study/Calibration.hpp"
#include "core/io/JsonInclude.hpp"
#include "core/io/JsonReader.hpp"
#include "core/run/SceneSpec.hpp"
#include "scenes/SceneTypes.hpp"
#include "core/study/Sweep.hpp"
#include "tests/Skip.hpp"

using namespace gp;
namespace fs = std::filesystem;

namespace {

const char* kData = "data/porcelain/porcelain_paper.json";

// The shipped files that include the porcelain tables, and which of the three tables each includes
// (the crush and calibration scenes keep their own dry-group constants for friction and bonds).
struct Shipped {
  const char* file;
  bool interactions_and_bonds;
};
const Shipped kShipped[] = {
    {"scenes/porcelain/die_pressing.json", true},  {"scenes/porcelain/paper_scale.json", true},
    {"scenes/porcelain/small_bed.json", true},     {"scenes/porcelain/accuracy_bed.json", true},
    {"scenes/porcelain/calibration_base.json", false}, {"scenes/granule/crush.json", false},
    {"tests/data/small_press.json", true},         {"scenes/porcelain/bulk_bed.json", true},
};
// bulk_bed_default.json includes the materials from the paper's file and its interactions and bonds
// from data/porcelain/bulk_bed_model.json (checked against the paper's below).

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("gp_include_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// The message a reader refuses the file with ("" when it reads it).
template <class Read>
std::string refusal(Read read, const fs::path& p) {
  try {
    (void)read(p.string());
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}
std::string refusal_of_scene(const fs::path& p) { return refusal([](const std::string& f) { return read_scene(f); }, p); }
std::string refusal_of_json(const fs::path& p) { return refusal([](const std::string& f) { return read_json_resolved(f); }, p); }

bool contains_include(const json& j) {
  if (j.is_object()) {
    if (j.contains("$include")) return true;
    for (const auto& v : j) if (contains_include(v)) return true;
  }
  if (j.is_array())
    for (const auto& v : j) if (contains_include(v)) return true;
  return false;
}

}  // namespace

TEST_CASE("Every shipped scene that includes data/porcelain/ gets the porcelain paper's tables", "[include][scene]") {
  const json data = read_json_resolved(kData);
  for (const Shipped& f : kShipped) {
    INFO(f.file);
    bool ok = false;
    const json raw = json::parse(read_text_file(f.file, ok));
    REQUIRE(ok);
    CHECK(raw["materials"].contains("$include"));  // by reference, not a copy
    CHECK(raw["interactions"].contains("$include") == f.interactions_and_bonds);
    CHECK(raw["bond_materials"].contains("$include") == f.interactions_and_bonds);
    const json j = read_json_resolved(f.file);
    CHECK_FALSE(contains_include(j));
    CHECK(j["materials"] == data["materials"]);
    if (f.interactions_and_bonds) {
      CHECK(j["interactions"] == data["interactions"]);
      CHECK(j["bond_materials"] == data["bond_materials"]);
    }
    const SceneSpec s = read_scene(f.file);  // the scene reader resolves them itself
    REQUIRE(s.materials.size() == 4);
    CHECK(s.materials[0].name == "kaolinite");
    CHECK(s.materials[0].young == 62e9);
    CHECK(s.materials[0].density == 2520.1);
    CHECK(s.materials[1].name == "albite");
    CHECK(s.materials[1].young == 85e9);
    CHECK(s.materials[2].name == "quartz");
    CHECK(s.materials[2].young == 71.7e9);
    CHECK(s.materials[2].poisson == 0.17);
    CHECK(s.materials[3].name == "steel");
    CHECK(s.materials[3].young == 210e9);
  }
}

TEST_CASE("The default scene's included Table 4 steps follow the moisture: friction and bond yield strength", "[include][scene][moisture]") {
  json j = read_json_resolved("scenes/porcelain/die_pressing.json");
  for (auto [w, yield, mu] : {std::tuple{1.5, 2e6, 0.65}, {7.5, 0.9e6, 0.55}, {12.5, 0.6e6, 0.45}}) {
    INFO("w = " << w);
    j["moisture"]["value_percent"] = w;
    const SceneSpec s = read_scene_text(j.dump(), "scenes/porcelain/die_pressing.json");
    REQUIRE(s.bond_materials.size() == 1);
    CHECK(s.bond_materials[0].yield_strength == yield);
    CHECK(s.bond_materials[0].young == 2e9);
    CHECK(s.bond_materials[0].poisson == 0.184);
    CHECK(s.interactions.get(0, 0).sliding_friction == mu);
    CHECK(s.interactions.get(1, 2).sliding_friction == mu);
    CHECK(s.interactions.get(0, 3).sliding_friction == 0.3);  // particle-steel
    CHECK(s.interactions.get(2, 3).restitution == 0.5);
  }
}

TEST_CASE("The bulk-bed model's data repeat Table 4 unchanged and add only the yield pressure and the bonds' other yields",
          "[include][scene][moisture]") {
  // data/porcelain/bulk_bed_model.json copies the paper's interactions and bond material (no merge
  // in includes): every key the paper gives must be equal, and the additions are exactly those its
  // _source states.
  const json paper = read_json_resolved(kData), model = read_json_resolved("data/porcelain/bulk_bed_model.json");
  REQUIRE(model["interactions"].size() == paper["interactions"].size());
  for (std::size_t k = 0; k < paper["interactions"].size(); ++k) {
    INFO("interaction " << k);
    json m = model["interactions"][k];
    const json& p = paper["interactions"][k];
    const bool steel = p["materials"][1] == "steel";
    CHECK(m.contains("yield_pressure_Pa") != steel);  // the primaries' contacts yield, particle-steel stays elastic
    m.erase("yield_pressure_Pa");
    CHECK(m == p);
  }
  json b = model["bond_materials"][0];
  for (const char* k : {"tangential_yield_Pa", "bending_yield_Pa", "torsion_yield_Pa"}) {
    INFO(k);
    CHECK(b[k] == paper["bond_materials"][0]["yield_strength_Pa"]);  // Table 4's strength, as in normal
    b.erase(k);
  }
  CHECK(b == paper["bond_materials"][0]);
  // Read at three moistures, the default bulk scene gets Table 4's bond steps and the p_y that
  // granupress calibrate fitted at 1.5 wt.% (scenes/porcelain/README.md) at each.
  json j = read_json_resolved("scenes/porcelain/bulk_bed_default.json");
  constexpr double kFitted = 11943215116.604921;
  for (auto [w, py, yield] : {std::tuple{1.5, kFitted, 2e6}, {7.5, kFitted, 0.9e6}, {12.5, kFitted, 0.6e6}}) {
    INFO("w = " << w);
    j["moisture"]["value_percent"] = w;
    const SceneSpec s = read_scene_text(j.dump(), "scenes/porcelain/bulk_bed_default.json");
    CHECK(s.contact_model == "hertz_mindlin_plastic");
    CHECK(s.interactions.get(0, 1).yield_pressure == py);
    CHECK(s.interactions.get(0, 3).yield_pressure == 0.0);
    CHECK(s.bond_materials[0].bending_yield == yield);
  }
}

TEST_CASE("The Table 3 laws are data: the generated header holds the data file's numbers", "[include][laws]") {
  const json t3 = read_json_resolved(kData)["compaction_laws"];
  CHECK(t3["green_density"]["a"] == 1.692);
  CHECK(t3["green_density"]["b"] == 0.02107);
  CHECK(t3["green_density"]["r2"] == 0.97);
  CHECK(t3["porosity"]["a"] == 39.11);
  CHECK(t3["porosity"]["b"] == -0.06025);
  CHECK(t3["porosity"]["r2"] == 0.90);
  CHECK(porcelain_table3::kGreenDensity_g_cm3.a == t3["green_density"]["a"].get<double>());
  CHECK(porcelain_table3::kGreenDensity_g_cm3.b == t3["green_density"]["b"].get<double>());
  CHECK(porcelain_table3::kGreenDensity_g_cm3.r2 == t3["green_density"]["r2"].get<double>());
  CHECK(porcelain_table3::kPorosity_percent.a == t3["porosity"]["a"].get<double>());
  CHECK(porcelain_table3::kPorosity_percent.b == t3["porosity"]["b"].get<double>());
  CHECK(porcelain_table3::kPorosity_percent.r2 == t3["porosity"]["r2"].get<double>());
  CHECK(porcelain_table3::kPressure_Pa == 25e6);
}

TEST_CASE("Includes nest relative to the including file, take JSON pointers and replace the whole object", "[include]") {
  const fs::path d = fresh_dir("nest");
  write(d / "t.json", R"({"a": [1, 2, {"b": "x"}], "c~d/e": 5, "m": {"$include": "sub/m.json"}})");
  write(d / "sub/m.json", R"({"k": {"$include": "../leaf.json#/v"}})");  // relative to sub/
  write(d / "leaf.json", R"({"v": [10, 20]})");
  write(d / "top.json", R"({"x": {"$include": "t.json#/a/2/b"}, "y": {"$include": "t.json#/c~0d~1e"},
                            "z": {"$include": "t.json#/m/k/1"}, "w": {"$include": "t.json"}, "n": {"$include": "t.json#"},
                            "list": [0, {"$include": "leaf.json#/v/0"}], "plain": {"k": 1}})");
  const json j = read_json_resolved((d / "top.json").string());
  CHECK(j["x"] == "x");
  CHECK(j["y"] == 5);
  CHECK(j["z"] == 20);
  CHECK(j["w"] == json::parse(R"({"a": [1, 2, {"b": "x"}], "c~d/e": 5, "m": {"k": [10, 20]}})"));
  CHECK(j["n"] == j["w"]);
  CHECK(j["list"] == json::parse("[0, 10]"));
  CHECK(j["plain"] == json::parse(R"({"k": 1})"));
  // The records name where the top-level includes sat.
  Diagnostics diag;
  diag.file = (d / "top.json").string();
  bool ok = false;
  json again = json::parse(read_text_file((d / "top.json").string(), ok));
  REQUIRE(ok);
  const auto rec = resolve_includes(again, (d / "top.json").string(), diag);
  CHECK(diag.errors.empty());
  REQUIRE(rec.size() == 6);
  CHECK(rec[0].pointer == "/list/1");  // document order (keys sorted)
  CHECK(rec[1].pointer == "/n");
  CHECK(rec[1].file == (d / "t.json").lexically_normal().string());
  CHECK(again == j);
}

TEST_CASE("A scene's resolved text is self-contained: it reads back anywhere to the same scene", "[include][scene][checkpoint]") {
  const SceneSpec s = read_scene("tests/data/small_press.json");
  CHECK(s.text.find("$include") == std::string::npos);
  CHECK(s.text.find("\"_includes_resolved\"") != std::string::npos);
  CHECK(s.text.find("../../data/porcelain/porcelain_paper.json#/materials") != std::string::npos);  // where it came from
  // As `resume` reads a checkpoint's scene text: from another folder, with no data/ beside it.
  const fs::path elsewhere = fresh_dir("elsewhere") / "scene.json";
  const SceneSpec r = read_scene_text(s.text, elsewhere.string());
  CHECK(r.text == s.text);
  CHECK(r.materials.size() == s.materials.size());
  CHECK(r.bond_materials[0].yield_strength == s.bond_materials[0].yield_strength);
  CHECK(r.interactions.get(0, 1).sliding_friction == s.interactions.get(0, 1).sliding_friction);
  // A scene without includes keeps its text as written.
  bool ok = false;
  const std::string loose = read_text_file("scenes/die_pressing/loose_spheres.json", ok);
  CHECK(read_scene_text(loose, "scenes/die_pressing/loose_spheres.json").text == loose);
}

TEST_CASE("A sweep and a calibration resolve their base scene's includes before their pointers are checked", "[include][sweep]") {
  const fs::path d = fresh_dir("sweep");
  const std::string base = fs::absolute("scenes/porcelain/die_pressing.json").string();
  write(d / "sweep.json", R"({"base_scene": ")" + base + R"(", "parameters": [{"path": "/bond_materials/0/yield_strength_Pa/values/0", "values": [1e6, 3e6]}]})");
  const SweepSpec s = read_sweep((d / "sweep.json").string());
  CHECK(s.base_text.find("$include") == std::string::npos);
  CHECK_FALSE(contains_include(s.base));
  const json run1 = scene_of_run(s, 1);
  CHECK(run1.at(json::json_pointer("/bond_materials/0/yield_strength_Pa/values/0")) == 3e6);
  CHECK(run1.at(json::json_pointer("/materials/0/name")) == "kaolinite");
  // The run's scene needs no other file: read from a folder with no data/ near it.
  const SceneSpec r = read_scene_text(run1.dump(2), (d / "run_1" / "scene.json").string());
  CHECK(r.bond_materials[0].yield_strength == 3e6);
  // A pointer past the included table is refused with the resolved table's size.
  write(d / "bad.json", R"({"base_scene": ")" + base + R"(", "parameters": [{"path": "/interactions/9/sliding_friction", "values": [0.5]}]})");
  try {
    (void)read_sweep((d / "bad.json").string());
    FAIL("a pointer past /interactions was accepted");
  } catch (const SceneError& e) {
    CHECK_THAT(e.what(), Catch::Contains("/interactions/9 is not in the base scene") && Catch::Contains("(/interactions has 9 entries)"));
  }
  const CalibrationSpec c = read_calibration("scenes/porcelain/calibration_example.json");
  CHECK(c.base_text.find("$include") == std::string::npos);
  CHECK(c.base["materials"][0]["young_Pa"] == 62e9);
}

TEST_CASE("Bad includes are refused naming the including file, the pointer, the resolved path and the problem", "[include][errors]") {
  const fs::path d = fresh_dir("errors");
  const std::string D = d.string() + "/";
  const std::string data = fs::absolute(kData).lexically_normal().string();
  write(d / "t.json", R"({"materials": [1, 2]})");

  // A missing file.
  write(d / "missing.json", R"({"scene": "die_pressing", "materials": {"$include": "nope.json#/materials"}})");
  CHECK_THAT(refusal_of_scene(d / "missing.json"),
             Catch::Contains(D + "missing.json: /materials: found {\"$include\": \"nope.json#/materials\"}: cannot open " + D +
                             "nope.json (no such file); allowed: a JSON file, its path relative to the folder of " + D + "missing.json"));
  write(d / "folder.json", R"({"m": {"$include": "."}})");
  CHECK_THAT(refusal_of_json(d / "folder.json"), Catch::Contains("(not a regular file)"));

  // Bad syntax in the included file.
  write(d / "broken.json", R"({"a": [1, 2})");
  write(d / "syntax.json", R"({"m": {"$include": "broken.json"}})");
  CHECK_THAT(refusal_of_json(d / "syntax.json"),
             Catch::Contains(D + "syntax.json: /m: found {\"$include\": \"broken.json\"}: bad syntax in " + D + "broken.json: not valid JSON"));

  // A pointer that is not in the file: a key (with a suggestion), an array entry, a value with no keys.
  write(d / "ptr.json", R"({"x": [0, {"$include": ")" + data + R"(#/bond_material/0"}], "y": {"$include": "t.json#/materials/2"},
                           "z": {"$include": "t.json#/materials/0/name"}, "s": {"$include": "t.json#materials"}})");
  const std::string p = refusal_of_json(d / "ptr.json");
  CHECK_THAT(p, Catch::Contains(D + "ptr.json: /x/1: found {\"$include\": \"" + data + "#/bond_material/0\"}: the pointer /bond_material/0 is not in " +
                                data + ": / has no key \"bond_material\" (did you mean \"bond_materials\"?)"));
  CHECK_THAT(p, Catch::Contains(D + "ptr.json: /y: found {\"$include\": \"t.json#/materials/2\"}: the pointer /materials/2 is not in " + D +
                                "t.json: /materials is an array of 2 entries, it has no entry \"2\""));
  CHECK_THAT(p, Catch::Contains("/z: found {\"$include\": \"t.json#/materials/0/name\"}: the pointer /materials/0/name is not in " + D +
                                "t.json: /materials/0 is a number, it has no /materials/0/name"));
  CHECK_THAT(p, Catch::Contains("/s: found {\"$include\": \"t.json#materials\"}: \"materials\" after the '#' is not a JSON pointer (it must start with '/')"));

  // A cycle through another file, and a file that includes itself; the inner error says where its file was included.
  write(d / "a.json", R"({"x": {"$include": "b.json"}})");
  write(d / "b.json", R"({"y": {"$include": "a.json#/x"}})");
  CHECK_THAT(refusal_of_json(d / "a.json"),
             Catch::Contains(D + "b.json: /y: found {\"$include\": \"a.json#/x\"}: a cycle: " + D + "a.json is already being included (" + D +
                             "a.json -> " + D + "b.json -> " + D + "a.json)") &&
                 Catch::Contains("(" + D + "b.json is included at /x of " + D + "a.json)"));
  write(d / "self.json", R"({"x": [{"$include": "./self.json"}]})");
  CHECK_THAT(refusal_of_json(d / "self.json"), Catch::Contains(D + "self.json: /x/0: found {\"$include\": \"./self.json\"}: a cycle"));

  // Nesting: 8 files deep is allowed, 9 is not.
  auto chain = [&](const std::string& stem, int depth) {
    for (int k = 0; k < depth; ++k)
      write(d / (stem + std::to_string(k) + ".json"), "{\"v\": {\"$include\": \"" + stem + std::to_string(k + 1) + ".json#/v\"}}");
    write(d / (stem + std::to_string(depth) + ".json"), R"({"v": 42})");
    return d / (stem + "0.json");
  };
  CHECK(read_json_resolved(chain("ok", 8).string())["v"] == 42);
  CHECK_THAT(refusal_of_json(chain("deep", 9)),
             Catch::Contains(D + "deep8.json: /v: found {\"$include\": \"deep9.json#/v\"}: includes nested more than 8 files deep") &&
                 Catch::Contains("allowed: at most 8"));

  // Not the exact form.
  write(d / "form.json", R"({"m": {"$include": "t.json", "_note": "x"}, "n": {"$include": 3}, "o": {"$include": "#/m"}})");
  const std::string f = refusal_of_json(d / "form.json");
  CHECK_THAT(f, Catch::Contains(D + "form.json: /m: found an object with \"$include\" and other keys (\"_note\")"));
  CHECK_THAT(f, Catch::Contains(D + "form.json: /n/$include: found 3, allowed: a string"));
  CHECK_THAT(f, Catch::Contains(D + "form.json: /o: found {\"$include\": \"#/m\"}: no file before the '#'"));
}

TEST_CASE("The command line refuses a scene with a bad include with exit code 2, and checks the default scene", "[include][cli]") {
  const char* bin = std::getenv("GRANUPRESS_BIN");
  REQUIRE(bin);
  const fs::path d = fresh_dir("cli");
  bool ok = false;
  std::string text = read_text_file("scenes/porcelain/die_pressing.json", ok);
  REQUIRE(ok);
  const std::string good = "../../data/porcelain/porcelain_paper.json#/materials";
  REQUIRE(text.find(good) != std::string::npos);
  text.replace(text.find(good), good.size(), "porcelain_paper.json#/materials");  // not beside this copy
  write(d / "scene.json", text);
  const std::string out = (d / "msg.txt").string();
  int rc = std::system((std::string(bin) + " check " + (d / "scene.json").string() + " > " + out + " 2>&1").c_str());
  CHECK(WEXITSTATUS(rc) == 2);
  bool read = false;
  CHECK_THAT(read_text_file(out, read), Catch::Contains((d / "scene.json").string() + ": /materials: found {\"$include\": \"porcelain_paper.json#/materials\"}: cannot open " +
                                                        (d / "porcelain_paper.json").string()));
  rc = std::system((std::string(bin) + " check scenes/porcelain/die_pressing.json > " + out + " 2>&1").c_str());
  CHECK(WEXITSTATUS(rc) == 0);
  // setup.sh's default scene, the bulk bed.
  rc = std::system((std::string(bin) + " check scenes/porcelain/bulk_bed_default.json > " + out + " 2>&1").c_str());
  CHECK(WEXITSTATUS(rc) == 0);
}

TEST_CASE("The scripts' resolver (core/io/scene_include.py) gives what granupress gives, and refuses the same cycle", "[include][python]") {
  if (!fs::exists("/usr/bin/python3")) gp::test::skip_test("no /usr/bin/python3");
  const fs::path d = fresh_dir("python");
  for (const Shipped& f : kShipped) {
    INFO(f.file);
    const std::string out = (d / "resolved.json").string();
    const int rc = std::system(("/usr/bin/python3 core/io/scene_include.py " + std::string(f.file) + " > " + out).c_str());
    REQUIRE(WEXITSTATUS(rc) == 0);
    bool ok = false;
    CHECK(json::parse(read_text_file(out, ok)) == read_json_resolved(f.file));
  }
  write(d / "a.json", R"({"x": {"$include": "b.json"}})");
  write(d / "b.json", R"({"y": {"$include": "a.json#/x"}})");
  const std::string msg = (d / "msg.txt").string();
  const int rc = std::system(("/usr/bin/python3 core/io/scene_include.py " + (d / "a.json").string() + " 2> " + msg).c_str());
  CHECK(WEXITSTATUS(rc) != 0);
  bool ok = false;
  CHECK_THAT(read_text_file(msg, ok), Catch::Contains((d / "b.json").string() + ": /y: found") && Catch::Contains("a cycle"));
}
