// SiloDischargeSpec: the "silo_discharge" section of a scene file (scenes/README.md#silo-discharge), validated, in SI units. Read by
// read_silo() (scenes/SiloDischargeSpec.cpp), registered in scenes/SceneTypes.cpp.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/run/SceneSpec.hpp"
#include "core/run/SceneType.hpp"

namespace gp {

struct SiloDischargeSpec final : SceneSection {
  std::string plug;                 // the wall that closes the orifice until the silo has settled
  SettleSpec settle;
  Vec3 outlet;                      // centre of the orifice (its z: the outlet plane) [m]
  double orifice = 0;               // diameter (3D) or slot width (plane strain) [m]
  double removal_depth = 0;         // grains this far below the outlet leave the run [m] (0: 3 largest diameters)
  double max_time = 10;             // of discharge [s]
  double stop_fraction = 0.99;      // stop when this fraction of the grains has left
  double no_flow_time = 0.5;        // or when none has left for this long [s]
  double flow_pattern_height = -1;  // band height above the outlet [m] (< 0: half the settled fill)
  double band_width = 0;            // of the band and of the wall and centre strips [m] (0: 2 largest diameters)
  double slot_length = 0;           // plane strain: the slot's length for Beverloo's rate per length [m] (0: a diameter)
  json record() const override;
};

// Reads the "silo_discharge" section o of the scene s (its walls are already read).
std::shared_ptr<const SceneSection> read_silo(JsonObject& o, SceneSpec& s);

}  // namespace gp
