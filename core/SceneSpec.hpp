// SceneSpec: everything a scene file says, after validation, in SI units. Plain data.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/Wall.hpp"
#include "generators/BondGenerator.hpp"
#include "generators/GranulePacking.hpp"
#include "generators/RandomInsertion.hpp"
#include "models/BondMaterial.hpp"
#include "models/Material.hpp"

namespace gp {

struct DiePressingSpec {
  std::string die, punch, floor;  // wall names
  double settle_max_time = 0.5;   // [s]
  double settle_min_time = 0.02;  // [s]
  double settle_speed = 0.005;    // settled when the fastest particle is slower than this [m/s]
  double settle_gravity_factor = 1;  // gravity x this while settling (small, stiff beds settle in
                                     // microseconds instead of milliseconds); back to 1 for pressing
  double punch_speed = 0.1;       // [m/s]
  double target_strain = 0;       // stop pressing at this strain (0: unused)
  double target_stress = 0;       // or at this punch stress [Pa] (0: unused)
  double hold_time = 0;           // [s]
  bool withdraw = true;
  double withdraw_speed = 0;      // [m/s], default = punch_speed
  bool park_punch_above_bed = false;  // generated bed: lift the punch above it at the start
};

// One granule: generated (packing + bonds) or loaded from a template, placed at `center`.
struct GranuleSource {
  std::optional<GranuleSpec> generate;
  std::string template_file;
  Vec3 center;
};

// A bed of granules in the die: copies of one or more granule types (generated or templates),
// placed without overlap in random orientations (generators/GranulePlacement.hpp).
struct GranuleBedSpec {
  std::vector<GranuleSource> types;  // `center` unused
  std::vector<int> counts;           // copies of each type
  std::string die, floor;            // wall names
  bool random_orientation = true;
  int candidates = 24;
  double clearance = 0.01;
  std::uint64_t seed = 1;
};

struct CrushSpec {
  std::string bottom, top;     // plate wall names
  double plate_speed = 0.1;    // top plate speed [m/s]
  double max_displacement = 0; // stop when the top plate has moved this far [m]
};

struct SceneSpec {
  std::string file;        // where it came from
  std::string text;        // the scene file as given (provenance)
  std::string type;        // "die_pressing" or "generic"
  std::string description;
  std::vector<Material> materials;
  InteractionTable interactions;
  std::string contact_model = "hertz_mindlin", rolling_model = "none";
  bool clip_attractive = false;
  Vec3 gravity{0, 0, -9.81};

  // Particles: generated, or read from a CSV file.
  std::vector<InsertionSpec> insertions;
  std::string particle_file;
  int particle_file_material = 0;
  std::optional<GranuleSource> granule;
  std::optional<GranuleBedSpec> granule_bed;

  std::vector<Wall> walls;

  // Solid bonds, from a file (paths are relative to the scene file).
  std::vector<BondMaterial> bond_materials;
  std::string bond_model;  // "elastic" or "elastic_plastic"; empty: no bonds
  std::string bond_file;
  int bond_file_material = 0;
  std::optional<BondSpec> bond_generate;  // bonds between neighbours of a generated granule

  // Time step: absolute, or a fraction of the critical step.
  double dt = 0;
  double dt_fraction = 0.2;
  bool allow_large_time_step = false;
  double impact_speed = 0;  // expected largest relative speed [m/s] (0: estimated)

  double skin = 0;           // [m] (0: from skin_fraction)
  double skin_fraction = 0.2;  // of the largest particle diameter

  double stop_time = 0;    // generic scenes: simulated time [s]

  double max_overlap_fraction = 0.25;  // monitor: overlap / smaller radius
  long monitor_every = 50;              // steps

  double series_interval = 0;      // [s] (0: about 1000 rows)
  double snapshot_interval = 0;    // [s] (0: only first and last)
  double progress_interval = 2.0;  // wall-clock seconds between progress lines

  std::optional<DiePressingSpec> die_pressing;
  std::optional<CrushSpec> crush;
};

// Reads and validates a scene file. Throws SceneError listing every problem.
SceneSpec read_scene(const std::string& path);
SceneSpec read_scene_text(const std::string& text, const std::string& name);

}  // namespace gp
