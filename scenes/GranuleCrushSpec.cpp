#include "scenes/GranuleCrushSpec.hpp"

#include <utility>

#include "core/run/SectionReading.hpp"

namespace gp {

std::shared_ptr<const SceneSection> read_crush(JsonObject& o, SceneSpec& s) {
  CrushSpec c;
  const std::vector<std::string> names = wall_names(s);
  c.bottom = o.string("bottom_wall", names);
  c.top = o.string("top_wall", names);
  c.plate_speed = o.number("plate_speed_m_s", 0, 1e3, std::nullopt, true, "m/s");
  c.max_displacement = o.number("max_displacement_m", 0, 10, std::nullopt, true, "m");
  o.finish();
  for (const auto& w : s.walls)
    if ((w.name == c.top || w.name == c.bottom) && w.type != Wall::Type::Plane && w.type != Wall::Type::Disc)
      o.diag().error(o.path(), "the plates must be \"plane\" or \"disc\" walls");
  return std::make_shared<const CrushSpec>(std::move(c));
}

json CrushSpec::record() const { return {{"plate_speed_m_s", plate_speed}, {"max_displacement_m", max_displacement}}; }

}  // namespace gp
