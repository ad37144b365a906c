// DiePressingSpec: the "die_pressing" section of a scene file (scenes/README.md#die-pressing), validated, in SI units. Read by
// read_die_pressing() (scenes/DiePressingSpec.cpp), registered in scenes/SceneTypes.cpp.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/run/SceneSpec.hpp"
#include "core/run/SceneType.hpp"

namespace gp {

// The experiment a die-pressing scene models: its measured laws y = a exp(b w) (w in wt.%, wet
// basis) for the green density and the porosity at a pressure (the porcelain paper's Table 3, in
// data/porcelain/), printed beside the run's own results.
struct CompactionReference {
  double pressure = 0;                  // [Pa]
  double density_a = 0, density_b = 0;  // wet green density [g/cm^3]
  double porosity_a = 0, porosity_b = 0;  // porosity [%]
  double w_wet_percent = 0;             // the scene's moisture, wet basis [wt.%]
};

struct DiePressingSpec final : SceneSection {
  std::string die, punch, floor;  // wall names
  SettleSpec settle;
  double punch_speed = 0.1;       // [m/s]
  double target_strain = 0;       // stop pressing at this strain (0: unused)
  double target_stress = 0;       // or at this punch stress [Pa] (0: unused)
  double hold_time = 0;           // [s]
  bool withdraw = true;
  double withdraw_speed = 0;      // [m/s], default = punch_speed
  double withdraw_distance = 0;   // lift the punch this far [m] (0: back to where pressing began)
  double relax_time = 0;          // after the withdrawal, the compact relaxes this long before it is measured [s]
  std::vector<double> report_strains{0.15, 0.35, 0.60};  // summary: stress at these strains
  double report_stress = 25e6;    // summary: density, porosity and strain when the stress first reaches this [Pa]
  bool park_punch_above_bed = false;  // generated bed: lift the punch above it at the start
  // Pore water (models/PoreWater.hpp) once the compact has no air left. Undrained: it stays and
  // carries load, the punch stress is the grains' plus the pore pressure. Drained: the excess leaves
  // the die (past the punch) and carries nothing, so the compact loses water. None: the grains
  // alone, however full the pores (the overlaps can take volume the compact does not have).
  enum class PoreWaterModel { Undrained, Drained, None };
  PoreWaterModel pore_water = PoreWaterModel::Undrained;
  double water_bulk_modulus = 2.2e9;  // [Pa]
  double water_density = 1000;        // [kg/m^3]
  std::optional<CompactionReference> experiment;
  json record() const override;
  double accuracy_loading_speed() const override { return punch_speed; }
};

// Reads the "die_pressing" section o of the scene s (its walls are already read).
std::shared_ptr<const SceneSection> read_die_pressing(JsonObject& o, SceneSpec& s);

}  // namespace gp
