// DirectShearSpec: the "direct_shear" section of a scene file (scenes/README.md#direct-shear), validated, in SI units. Read by
// read_direct_shear() (scenes/DirectShearSpec.cpp), registered in scenes/SceneTypes.cpp.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/run/SceneSpec.hpp"
#include "core/run/SceneType.hpp"

namespace gp {

// Jenike direct shear (wheat: Sarnavi et al. 2013; biomass: Przywara et al. 2024) in a "shear_cell" wall: the grains settle,
// the lid is lowered onto them and holds the consolidation stress by servo control, the upper ring
// and the lid are optionally pre-sheared at that stress, the lid then holds the shear test's normal
// stress, and the upper ring and lid move sideways at constant speed. One normal stress per run; a
// sweep over normal_stress_Pa gives the yield locus (granupress fit-law --law yield_locus).
struct DirectShearSpec final : SceneSection {
  std::string cell;                  // name of a "shear_cell" wall
  bool box = false;                  // the cell is a box (its walls are plates), not a cylinder
  double cell_length = 0;            // the cell's diameter, or a box's length along the shear [m]
  double cell_area = 0;              // its cross-section, pi D^2 / 4 or length x depth [m^2]
  SettleSpec settle;
  double normal_stress = 0;          // during the shear test [Pa]
  double consolidation_stress = 0;   // while consolidating and pre-shearing [Pa] (default: normal_stress)
  double servo_speed = 0.01;         // the lid's largest servo speed [m/s]
  double servo_integral_time = -1;   // the servo's integral time [s] (< 0: 5 % of the shear test's duration)
  double servo_tolerance = 0.02;     // the lid stress is held when within this fraction of the target
  double servo_gain = 0.1;           // fraction of the force error the lid's contact springs remove per step (0: fixed speed scale)
  double hold_time = 0.01;           // ... for this long [s] (consolidation, and the change of stress)
  double max_hold_time = 0.5;        // longest wait for the servo to hold [s]
  double shear_speed = 0.01;         // [m/s]
  double preshear_displacement = 0;  // pre-shear travel [m] (0: no pre-shear)
  double reading_fraction = 0.05;    // read the shear force at displacement = this x the cell length (diameter)
  double max_displacement_fraction = 0.06;  // shear until this x the cell length
  double reading_window_fraction = 0.005;   // the reading averages over +- this x the length
  json record() const override;
};

// Reads the "direct_shear" section o of the scene s (its walls are already read).
std::shared_ptr<const SceneSection> read_direct_shear(JsonObject& o, SceneSpec& s);

}  // namespace gp
