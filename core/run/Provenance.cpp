#include "core/run/Provenance.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/run/BuiltScene.hpp"
#include "core/run/SceneSpec.hpp"

namespace gp {

namespace {
// JSON has no infinity: "never" bond limits are written as null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json vec(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }
}  // namespace

std::string settings_used_json(const SceneSpec& spec, const BuiltScene& b, int threads) {
  using nlohmann::json;
  const System& s = b.sys;
  json j;
  j["type"] = spec.type;
  j["threads"] = threads;
  j["particles"] = s.p.size();
  j["bonds"] = s.bonds.size();
  j["contact_model"] = spec.contact_model;
  j["rolling_model"] = spec.rolling_model;
  j["clip_attractive"] = spec.contact_options.clip_attractive;
  j["tangential_cap"] = spec.contact_options.spring_only_cap ? "spring" : "total";
  j["contact_between_bonded"] = spec.contact_between_bonded;
  j["bond_model"] = spec.bond_model;
  j["gravity_m_s2"] = vec(spec.gravity);
  json mats = json::array();
  for (std::size_t m = 0; m < s.materials.size(); ++m) {
    const Material& x = s.materials[m];
    json o{{"name", x.name}, {"density_kg_m3", x.density}, {"young_Pa", x.young}, {"poisson", x.poisson}};
    if (x.rigid) o["rigid"] = true;
    if (!s.material_base.empty()) o["copy_of"] = s.material_base[m];
    mats.push_back(o);
  }
  j["materials"] = mats;
  json inter = json::array();
  for (int a = 0; a < s.interactions.n; ++a)
    for (int c = a; c < s.interactions.n; ++c) {
      if (!s.interactions.has(a, c)) continue;
      const Interaction& x = s.interactions.get(a, c);
      inter.push_back({{"materials", {a, c}}, {"restitution", x.restitution}, {"sliding_friction", x.sliding_friction},
                       {"rolling_friction", x.rolling_friction}, {"kn_N_m", x.kn}, {"ks_N_m", x.ks}});
    }
  j["interactions"] = inter;
  json bm = json::array();
  for (const BondMaterial& x : s.bond_materials)
    bm.push_back({{"name", x.name}, {"young_Pa", x.young}, {"poisson", x.poisson}, {"normal_strength_Pa", number(x.normal_strength)},
                  {"shear_strength_Pa", number(x.shear_strength)}, {"yield_strength_Pa", number(x.yield_strength)},
                  {"compression_yield_ratio", x.compression_yield_ratio}, {"tangential_yield_Pa", number(x.tangential_yield)},
                  {"bending_yield_Pa", number(x.bending_yield)}, {"torsion_yield_Pa", number(x.torsion_yield)},
                  {"fracture_strain_tension", number(x.fracture_strain_tension)},
                  {"fracture_strain_compression", number(x.fracture_strain_compression)}});
  j["bond_materials"] = bm;
  if (spec.moisture) {
    j["moisture"] = {{"dry_basis_X", spec.moisture->X}, {"percent", spec.moisture->law_percent(spec.moisture->X)},
                     {"basis", spec.moisture->wet_basis ? "wet" : "dry"}, {"clamp", spec.moisture->clamp},
                     {"granule_std_percent", spec.moisture->granule_std_percent}, {"parameters_used", spec.moisture_record}};
    if (!b.granule_moisture_percent.empty()) j["moisture"]["granule_percent"] = b.granule_moisture_percent;
  }
  if (spec.accuracy) {
    // What the error budget set, so that the run's record says where its knobs came from.
    const auto& a = *spec.accuracy;
    const AccuracySetting& p = a.pick.setting;
    j["accuracy"] = {{"rules_file", a.rules_file}, {"set_by_budget", a.applied}, {"explicit", a.explicit_},
                     {"predicted_stress_rel_error", p.stress_rel_error}, {"predicted_density_rel_error", p.density_rel_error},
                     {"within_budget", a.pick.within_budget}};
    if (a.budget.stress_rel_error) j["accuracy"]["stress_rel_error"] = *a.budget.stress_rel_error;
    if (a.budget.density_rel_error) j["accuracy"]["density_rel_error"] = *a.budget.density_rel_error;
  }
  j["time_step"] = {{"chosen_s", b.ts.chosen}, {"fraction_of_limit", b.ts.fraction}, {"limit_s", b.ts.critical},
                    {"rayleigh_s", b.ts.rayleigh}, {"contact_time_s", b.ts.contact_time}, {"impact_speed_m_s", b.ts.impact_speed},
                    {"bond_axial_s", number(b.ts.bond_axial)}, {"bond_rotational_s", number(b.ts.bond_rotational)}};
  j["mass_scale"] = s.mass_scale;
  j["skin_m"] = s.search.skin;
  j["monitor"] = {{"max_overlap_fraction", spec.max_overlap_fraction}, {"every_steps", spec.monitor_every}};
  j["output"] = {{"series_interval_s", spec.series_interval}, {"snapshot_interval_s", spec.snapshot_interval},
                 {"progress_interval_s", spec.progress_interval}};
  json walls = json::array();
  for (const Wall& w : s.walls) walls.push_back({{"name", w.name}, {"material", w.material}, {"stages", w.motion.stages.size()}});
  j["walls"] = walls;
  // The scene type's own section, as its spec records itself.
  // (A row without a record key, "generic", records its keys at the top.)
  if (spec.section && spec.scene_type) {
    if (spec.scene_type->record_key) j[spec.scene_type->record_key] = spec.section->record();
    else j.update(spec.section->record());
  }
  j["plane_strain"] = spec.plane_strain;
  return j.dump(1);
}

}  // namespace gp
