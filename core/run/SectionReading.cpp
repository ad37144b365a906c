#include "core/run/SectionReading.hpp"

#include <iomanip>
#include <sstream>

namespace gp {

std::string format_number(double v) {
  std::ostringstream o;
  o << std::setprecision(6) << v;
  return o.str();
}

std::vector<std::string> wall_names(const SceneSpec& s) {
  std::vector<std::string> names;
  for (const auto& w : s.walls) names.push_back(w.name);
  return names;
}

void read_settle(JsonObject& o, SettleSpec& st, bool with_gravity_factor, bool with_friction) {
  auto so = o.object("settle");
  if (!so) return;
  st.max_time = so->number("max_time_s", 0, kInf, st.max_time, false, "s");
  st.min_time = so->number("min_time_s", 0, st.max_time, std::min(st.min_time, st.max_time), false, "s");
  st.speed = so->number("speed_m_s", 0, kInf, st.speed, true, "m/s");
  if (with_gravity_factor) st.gravity_factor = so->number("gravity_factor", 0, 1e7, 1.0, true);
  if (with_friction && so->has("friction")) st.friction = so->number("friction", 0, 100, std::nullopt, false);
  if (with_friction && so->has("rolling_friction"))
    st.rolling_friction = so->number("rolling_friction", 0, 100, std::nullopt, false);
  so->finish();
}

void add_settle_record(json& j, const SettleSpec& st, bool min_time, bool gravity_factor) {
  j["settle_max_time_s"] = st.max_time;
  if (min_time) j["settle_min_time_s"] = st.min_time;
  j["settle_speed_m_s"] = st.speed;
  if (gravity_factor) j["settle_gravity_factor"] = st.gravity_factor;
}

}  // namespace gp
