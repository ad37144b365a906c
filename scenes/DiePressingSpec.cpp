#include "scenes/DiePressingSpec.hpp"

#include <utility>

#include "core/run/SectionReading.hpp"

namespace gp {

std::shared_ptr<const SceneSection> read_die_pressing(JsonObject& o, SceneSpec& s) {
  DiePressingSpec d;
  const std::vector<std::string> names = wall_names(s);
  d.die = o.string("die_wall", names);
  d.punch = o.string("punch_wall", names);
  d.floor = o.string("floor_wall", names);
  read_settle(o, d.settle, true);
  d.punch_speed = o.number("punch_speed_m_s", 0, 1e3, std::nullopt, true, "m/s");
  d.target_strain = o.number("target_strain", 0, 0.95, 0.0, false);
  d.target_stress = o.number("target_stress_Pa", 0, kInf, 0.0, false, "Pa");
  if ((d.target_strain > 0) == (d.target_stress > 0))
    o.diag().error(o.path(), "give exactly one of \"target_strain\" (0 to 0.95) and \"target_stress_Pa\" (> 0)");
  d.hold_time = o.number("hold_s", 0, kInf, 0.0, false, "s");
  d.withdraw = o.boolean("withdraw", true);
  d.withdraw_speed = o.number("withdraw_speed_m_s", 0, 1e3, d.punch_speed, true, "m/s");
  d.withdraw_distance = o.number("withdraw_m", 0, kInf, 0.0, false, "m");
  d.relax_time = o.number("relax_s", 0, kInf, 0.0, false, "s");
  if (d.relax_time > 0 && !d.withdraw) o.diag().error(o.path() + "/relax_s", "the compact relaxes after the withdrawal: set \"withdraw\": true");
  if (auto pw = o.object("pore_water")) {
    const std::string m = pw->string("model", {"undrained", "drained", "none"}, "undrained");
    d.pore_water = m == "undrained" ? DiePressingSpec::PoreWaterModel::Undrained
                   : m == "drained" ? DiePressingSpec::PoreWaterModel::Drained
                                    : DiePressingSpec::PoreWaterModel::None;
    d.water_bulk_modulus = pw->number("bulk_modulus_Pa", 1e6, 1e12, d.water_bulk_modulus, true, "Pa");
    d.water_density = pw->number("water_density_kg_m3", 1, 1e5, d.water_density, true, "kg/m^3");
    pw->finish();
  }
  if (auto e = o.object("experiment")) {
    // The measured compaction laws, usually {"$include": ".../porcelain_paper.json#/compaction_laws"}.
    CompactionReference ref;
    (void)e->string("law", {"y = a exp(b w)"}, "y = a exp(b w)");
    (void)e->string("moisture", {"w, wt.% wet basis"}, "w, wt.% wet basis");
    ref.pressure = e->number("pressure_Pa", 0, kInf, std::nullopt, true, "Pa");
    const auto law = [&](const char* key, const char* unit, double& a, double& b) {
      if (auto l = e->object(key, true)) {
        (void)l->string("unit", {unit});
        a = l->number("a", 0, kInf, std::nullopt, true);
        b = l->number("b", -kInf, kInf, std::nullopt, false);
        (void)l->number("r2", 0, 1, 0.0, false);
        l->finish();
      }
    };
    law("green_density", "g/cm3", ref.density_a, ref.density_b);
    law("porosity", "%", ref.porosity_a, ref.porosity_b);
    e->finish();
    if (!s.moisture) e->diag().error(e->path(), "the experiment's laws are read at the scene's moisture: give /moisture");
    else ref.w_wet_percent = 100 * dry_to_wet(s.moisture->X);
    d.experiment = ref;
  }
  if (auto r = o.object("report")) {
    if (r->has("strains")) d.report_strains = r->number_array("strains", 1);
    for (std::size_t k = 0; k < d.report_strains.size(); ++k)
      if (!(d.report_strains[k] > 0 && d.report_strains[k] < 1))
        r->diag().error(r->path() + "/strains/" + std::to_string(k), "found " + format_number(d.report_strains[k]) + "; allowed: a strain > 0 and < 1");
    d.report_stress = r->number("stress_Pa", 0, kInf, d.report_stress, true, "Pa");
    r->finish();
  }
  o.finish();
  for (const auto& w : s.walls) {
    if (w.name == d.punch && w.type != Wall::Type::Disc && w.type != Wall::Type::Plane)
      o.diag().error(o.path() + "/punch_wall", "the punch must be a \"disc\" or \"plane\" wall");
    if (w.name == d.punch && !w.motion.stages.empty())
      o.diag().error(o.path() + "/punch_wall", "the punch's motion is set by the scene: remove its \"motion\"");
    if (w.name == d.die && w.type != Wall::Type::Cylinder)
      o.diag().error(o.path() + "/die_wall", "the die must be a \"cylinder\" wall");
  }
  // A generated granule bed fills this die above this floor unless it names its own walls, and the
  // punch is parked above it once it is built (its height is known only then).
  if (s.granule_bed) {
    if (s.granule_bed->die.empty()) s.granule_bed->die = d.die;
    if (s.granule_bed->floor.empty()) s.granule_bed->floor = d.floor;
    d.park_punch_above_bed = true;
  }
  return std::make_shared<const DiePressingSpec>(std::move(d));
}

json DiePressingSpec::record() const {
  json j = {{"punch_speed_m_s", punch_speed}, {"target_strain", target_strain}, {"target_stress_Pa", target_stress},
            {"hold_time_s", hold_time}, {"withdraw", withdraw}, {"withdraw_speed_m_s", withdraw_speed},
            {"report_strains", report_strains}, {"report_stress_Pa", report_stress},
            {"pore_water", pore_water == PoreWaterModel::Undrained ? "undrained" : pore_water == PoreWaterModel::Drained ? "drained" : "none"}, {"pore_water_bulk_modulus_Pa", water_bulk_modulus}};
  add_settle_record(j, settle, true, true);
  return j;
}

}  // namespace gp
