// GranuleCrushSpec: the "crush" section of a scene file (scenes/README.md#granule-crush), validated, in SI units. Read by
// read_crush() (scenes/GranuleCrushSpec.cpp), registered in scenes/SceneTypes.cpp.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/run/SceneSpec.hpp"
#include "core/run/SceneType.hpp"

namespace gp {

struct CrushSpec final : SceneSection {
  std::string bottom, top;     // plate wall names
  double plate_speed = 0.1;    // top plate speed [m/s]
  double max_displacement = 0; // stop when the top plate has moved this far [m]
  json record() const override;
};

// Reads the "crush" section o of the scene s (its walls are already read).
std::shared_ptr<const SceneSection> read_crush(JsonObject& o, SceneSpec& s);

}  // namespace gp
