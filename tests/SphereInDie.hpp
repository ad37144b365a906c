// A glass sphere (radius R) resting on the steel floor of a die (radius Rd) with the punch just
// above it: the die-pressing scene of the unloading and pore-water tests (tests/scenes/), pressed
// as placed. The caller adds the pressing itself (speed, target, hold, relaxation, pore water).
#pragma once
#include "core/io/JsonReader.hpp"

namespace gp::test {

inline json sphere_in_die(double R, double Rd, double moisture_wet_percent) {
  return json{
      {"scene", "die_pressing"},
      {"materials", {{{"name", "glass"}, {"density_kg_m3", 2500}, {"young_Pa", 6.3e10}, {"poisson", 0.22}},
                     {{"name", "steel"}, {"density_kg_m3", 7800}, {"young_Pa", 2.1e11}, {"poisson", 0.3}}}},
      {"interactions", {{{"materials", {"glass", "glass"}}, {"restitution", 0.5}, {"sliding_friction", 0.3}},
                        {{"materials", {"glass", "steel"}}, {"restitution", 0.5}, {"sliding_friction", 0.3}}}},
      {"particles", {{"list", {{{"position_m", {0, 0, R}}, {"radius_m", R}, {"material", "glass"}}}}}},
      {"walls",
       {{{"name", "die"}, {"type", "cylinder"}, {"material", "steel"}, {"point_m", {0, 0, 0}}, {"axis", {0, 0, 1}}, {"radius_m", Rd}},
        {{"name", "floor"}, {"type", "plane"}, {"material", "steel"}, {"point_m", {0, 0, 0}}, {"normal", {0, 0, 1}}},
        {{"name", "punch"}, {"type", "disc"}, {"material", "steel"}, {"point_m", {0, 0, 2.2 * R}}, {"normal", {0, 0, -1}}, {"radius_m", Rd}}}},
      {"die_pressing", {{"die_wall", "die"}, {"punch_wall", "punch"}, {"floor_wall", "floor"}, {"settle", {{"max_time_s", 0}}}}},
      {"moisture", {{"value_percent", moisture_wet_percent}, {"basis", "wet"}}},
      {"time_step", {{"fraction_of_critical", 0.3}}},
      {"output", {{"series_interval_s", 1e-5}}}};
}

}  // namespace gp::test
