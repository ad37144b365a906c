#include "scenes/ConfinedCompressionSpec.hpp"

#include <utility>

#include "core/run/SectionReading.hpp"

namespace gp {

std::shared_ptr<const SceneSection> read_confined(JsonObject& o, SceneSpec& s) {
  ConfinedCompressionSpec c;
  c.box = o.string("box_wall");
  int planes = 0;
  for (const auto& w : s.walls)
    if (w.name.rfind(c.box + "/", 0) == 0 && w.name.size() == c.box.size() + 3) ++planes;
  if (planes != 6) o.diag().error(o.path() + "/box_wall", "\"" + c.box + "\" is not a wall of type \"box\"");
  for (const auto& w : s.walls)
    if (w.name == c.box + "/z+" && !w.motion.stages.empty())
      o.diag().error(o.path() + "/box_wall", "the lid's motion is set by the scene: remove the box's \"motion\"");
  read_settle(o, c.settle, false, true);
  c.lid_speed = o.number("lid_speed_m_s", 0, 1e3, std::nullopt, true, "m/s");
  c.reference_pressure = o.number("reference_pressure_Pa", 0, kInf, c.reference_pressure, true, "Pa");
  c.unload = o.boolean("unload", true);
  c.lateral_axis = o.string("lateral_axis", {"x", "y"}, "x") == "x" ? 0 : 1;
  if (o.has("report_pressures_Pa")) c.report_pressures = o.number_array("report_pressures_Pa", 1);
  for (std::size_t k = 0; k < c.report_pressures.size(); ++k)
    if (!(c.report_pressures[k] > 0 && c.report_pressures[k] <= c.reference_pressure))
      o.diag().error(o.path() + "/report_pressures_Pa/" + std::to_string(k),
                     "found " + format_number(c.report_pressures[k]) + "; allowed: > 0 and at most the reference pressure");
  c.window_fraction = o.number("fit_window_fraction", 0, 0.5, c.window_fraction, true);
  o.finish();
  return std::make_shared<const ConfinedCompressionSpec>(std::move(c));
}

json ConfinedCompressionSpec::record() const {
  json j = {{"lid_speed_m_s", lid_speed}, {"reference_pressure_Pa", reference_pressure}, {"unload", unload},
            {"lateral_axis", lateral_axis == 0 ? "x" : "y"}, {"report_pressures_Pa", report_pressures},
            {"fit_window_fraction", window_fraction}};
  add_settle_record(j, settle, false, false);
  if (settle.friction) j["settle_friction"] = *settle.friction;
  if (settle.rolling_friction) j["settle_rolling_friction"] = *settle.rolling_friction;
  return j;
}

}  // namespace gp
