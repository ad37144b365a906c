#include "scenes/SiloDischargeSpec.hpp"

#include <utility>

#include "core/run/SectionReading.hpp"

namespace gp {

std::shared_ptr<const SceneSection> read_silo(JsonObject& o, SceneSpec& s) {
  SiloDischargeSpec c;
  c.plug = o.string("orifice_plug", wall_names(s));
  read_settle(o, c.settle, true);
  c.outlet = o.vec3("outlet_m");
  c.orifice = o.number("orifice_m", 0, kInf, std::nullopt, true, "m");
  c.removal_depth = o.number("removal_depth_m", 0, kInf, 0.0, false, "m");
  c.max_time = o.number("max_time_s", 0, kInf, c.max_time, true, "s");
  c.stop_fraction = o.number("stop_fraction", 0, 1, c.stop_fraction, true);
  c.no_flow_time = o.number("no_flow_time_s", 0, kInf, c.no_flow_time, true, "s");
  c.flow_pattern_height = o.number("flow_pattern_height_m", 0, kInf, -1.0, false, "m");
  c.band_width = o.number("band_width_m", 0, kInf, 0.0, false, "m");
  c.slot_length = o.number("slot_length_m", 0, kInf, 0.0, false, "m");
  o.finish();
  return std::make_shared<const SiloDischargeSpec>(std::move(c));
}

json SiloDischargeSpec::record() const {
  json j = {{"orifice_plug", plug}, {"outlet_m", {outlet.x, outlet.y, outlet.z}}, {"orifice_m", orifice},
            {"removal_depth_m", removal_depth}, {"max_time_s", max_time}, {"stop_fraction", stop_fraction},
            {"no_flow_time_s", no_flow_time}, {"flow_pattern_height_m", flow_pattern_height},
            {"band_width_m", band_width}, {"slot_length_m", slot_length}};
  add_settle_record(j, settle, true, true);
  return j;
}

}  // namespace gp
