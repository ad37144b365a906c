// ConfinedCompressionSpec: the "confined_compression" section of a scene file (scenes/README.md#confined-compression), validated, in SI units. Read by
// read_confined() (scenes/ConfinedCompressionSpec.cpp), registered in scenes/SceneTypes.cpp.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/run/SceneSpec.hpp"
#include "core/run/SceneType.hpp"

namespace gp {

// Confined uniaxial compression in a rectangular box (the rapeseed paper): grains settle, the lid
// (the box's top plane) moves down at constant speed until its pressure reaches the reference, then
// moves back up. Lateral pressure is read on the box's faces normal to `lateral_axis`.
struct ConfinedCompressionSpec final : SceneSection {
  std::string box;                 // name of a "box" wall: its planes box/x-, ..., box/z+ (the lid)
  SettleSpec settle;                // (no gravity factor)
  double lid_speed = 0.05;         // [m/s]
  double reference_pressure = 1e5; // [Pa]
  bool unload = true;
  int lateral_axis = 0;            // 0: the x faces (the large faces of the paper's thin box), 1: y
  std::vector<double> report_pressures{25e3, 50e3, 75e3, 100e3};  // summary: E and k at these [Pa]
  double window_fraction = 0.1;    // local fits over +- this x the reference pressure
  json record() const override;
};

// Reads the "confined_compression" section o of the scene s (its walls are already read).
std::shared_ptr<const SceneSection> read_confined(JsonObject& o, SceneSpec& s);

}  // namespace gp
