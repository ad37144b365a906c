// SectionReading: the pieces of scene-file reading that the scene types' own section readers
// (scenes/*Spec.cpp) share with the reader of the common parts (core/run/SceneReader.cpp).
#pragma once
#include <string>
#include <vector>

#include "core/io/JsonReader.hpp"
#include "core/run/SceneSpec.hpp"

namespace gp {

// The open upper end of an allowed range.
inline constexpr double kInf = JsonObject::kInf;

// A number as messages print it (6 significant digits).
std::string format_number(double v);
// The names of the scene's walls, the allowed values of a key that names one.
std::vector<std::string> wall_names(const SceneSpec& s);
// "settle": {"max_time_s", "min_time_s", "speed_m_s"[, "gravity_factor"][, "friction", "rolling_friction"]},
// shared by the scene types that let grains settle before their test (the friction keys only where
// the scene type switches them, core/run/SettleFriction.hpp).
void read_settle(JsonObject& o, SettleSpec& st, bool with_gravity_factor, bool with_friction = false);
// Adds a settle block's keys to a section's settings record ("settle_max_time_s", ...).
void add_settle_record(json& j, const SettleSpec& st, bool min_time, bool gravity_factor);

}  // namespace gp
