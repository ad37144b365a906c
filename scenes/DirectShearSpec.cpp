#include "scenes/DirectShearSpec.hpp"

#include <utility>

#include "core/run/SectionReading.hpp"

namespace gp {

std::shared_ptr<const SceneSection> read_direct_shear(JsonObject& o, SceneSpec& s) {
  DirectShearSpec c;
  c.cell = o.string("cell_wall");
  bool found = false;
  for (const auto& cell : s.shear_cells)
    if (cell.name == c.cell) {
      found = true;
      c.box = cell.box;
      c.cell_length = cell.length;
      c.cell_area = cell.area;
    }
  if (!found && !c.cell.empty()) o.diag().error(o.path() + "/cell_wall", "\"" + c.cell + "\" is not a wall of type \"shear_cell\"");
  read_settle(o, c.settle, true);
  c.normal_stress = o.number("normal_stress_Pa", 0, kInf, std::nullopt, true, "Pa");
  c.consolidation_stress = o.number("consolidation_stress_Pa", 0, kInf, c.normal_stress, true, "Pa");
  if (auto sv = o.object("servo")) {
    c.servo_speed = sv->number("max_speed_m_s", 0, 1e3, c.servo_speed, true, "m/s");
    c.servo_integral_time = sv->has("integral_time_s") ? sv->number("integral_time_s", 0, kInf, 0.0, false, "s") : -1.0;
    c.servo_tolerance = sv->number("tolerance", 0, 0.5, c.servo_tolerance, true);
    c.servo_gain = sv->number("gain", 0, 1, c.servo_gain, false);
    c.hold_time = sv->number("hold_s", 0, kInf, c.hold_time, false, "s");
    c.max_hold_time = sv->number("max_wait_s", c.hold_time, kInf, std::max(c.max_hold_time, c.hold_time), true, "s");
    sv->finish();
  }
  c.shear_speed = o.number("shear_speed_m_s", 0, 1e3, std::nullopt, true, "m/s");
  c.preshear_displacement = o.number("preshear_displacement_m", 0, kInf, 0.0, false, "m");
  c.reading_fraction = o.number("reading_displacement_fraction", 0, 1, c.reading_fraction, true);
  c.max_displacement_fraction = o.number("max_displacement_fraction", c.reading_fraction, 1, std::max(c.max_displacement_fraction, 1.2 * c.reading_fraction), true);
  c.reading_window_fraction = o.number("reading_window_fraction", 0, c.reading_fraction, std::min(c.reading_window_fraction, 0.5 * c.reading_fraction), true);
  if (c.reading_fraction + c.reading_window_fraction > c.max_displacement_fraction)
    o.diag().error(o.path() + "/max_displacement_fraction", "found " + format_number(c.max_displacement_fraction) +
                       "; allowed: at least the reading displacement plus its window (" + format_number(c.reading_fraction + c.reading_window_fraction) + ")");
  o.finish();
  return std::make_shared<const DirectShearSpec>(std::move(c));
}

json DirectShearSpec::record() const {
  json j = {{"normal_stress_Pa", normal_stress}, {"consolidation_stress_Pa", consolidation_stress},
            {"shear_speed_m_s", shear_speed}, {"preshear_displacement_m", preshear_displacement},
            {"servo_max_speed_m_s", servo_speed}, {"servo_integral_time_s", servo_integral_time},
            {"servo_tolerance", servo_tolerance}, {"servo_gain", servo_gain}, {"servo_hold_s", hold_time},
            {"servo_max_wait_s", max_hold_time}, {"reading_displacement_fraction", reading_fraction},
            {"reading_window_fraction", reading_window_fraction}, {"max_displacement_fraction", max_displacement_fraction}};
  add_settle_record(j, settle, true, true);
  return j;
}

}  // namespace gp
