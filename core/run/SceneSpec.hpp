// SceneSpec: everything a scene file says, after validation, in SI units. Plain data.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/run/ExtraSeries.hpp"
#include "core/run/AccuracyRules.hpp"
#include "core/run/SceneType.hpp"
#include "core/engine/Wall.hpp"
#include "core/engine/Clumps.hpp"
#include "generators/BondGenerator.hpp"
#include "generators/GranulePacking.hpp"
#include "generators/GranulePour.hpp"
#include "generators/RandomInsertion.hpp"
#include "models/BondMaterial.hpp"
#include "models/Material.hpp"
#include "models/MoistureLaw.hpp"
#include "models/SwellingBed.hpp"

namespace gp {

// Settling before a test: settled when the fastest particle is slower than `speed` after
// `min_time`, at the latest at `max_time`; gravity x `gravity_factor` meanwhile (small, stiff beds
// settle in microseconds instead of milliseconds), back to the scene's for the test.
struct SettleSpec {
  double max_time = 0.5;     // [s]
  double min_time = 0.02;    // [s]
  double speed = 0.005;      // [m/s]
  double gravity_factor = 1;
  // Friction while settling, every pair (particles and walls), back to the scene's when the test
  // begins; unset: unchanged. A frictionless fill packs as densely as spheres can (random close
  // packing), as a vibrated or levelled fill does.
  std::optional<double> friction, rolling_friction;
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
  std::optional<PourSpec> pour;  // "fill": {"method": "pour"}: poured to rest as spheres first
  double fill_mass = 0;          // > 0: as many granules as make this mass (solid and water) [kg]; counts are then shares
};


// The scene's moisture content. Inside: dry basis X (kg water / kg dry solid). Laws are indexed by
// w in percent on the basis the scene declares (`basis`), as the source tables are.
struct MoistureSpec {
  double X = 0;               // dry basis [-]
  bool wet_basis = true;      // the scene's (and its laws') basis: wet (paper's wt.%) or dry
  bool clamp = false;         // laws clamp w to their range instead of refusing it
  // Per granule (granule beds): w_percent ~ normal(mean = the scene's, std), truncated to [min, max].
  double granule_std_percent = 0, granule_min_percent = 0, granule_max_percent = 100;
  std::uint64_t granule_seed = 1;
  double law_percent(double x) const { return 100 * (wet_basis ? dry_to_wet(x) : x); }
  double to_dry(double percent) const { return wet_basis ? wet_to_dry(percent / 100) : percent / 100; }
};

// A parameter given as a moisture law: where it goes, and the law.
struct MoistureParameter {
  enum class Target { Young, Restitution, SlidingFriction, RollingFriction, YieldPressure, BondYoung, BondYield,
                      BondTangentialYield, BondBendingYield, BondTorsionYield, BondFractureTension };
  Target target = Target::Young;
  int a = 0, b = 0;   // material index (a), or interaction pair (a, b), or bond material (a)
  MoistureLaw law;
  std::string path;   // JSON path, for messages and the record
};


struct SceneSpec {
  std::string file;        // where it came from
  std::string text;        // the scene file as given, or with its $includes resolved (provenance, checkpoints)
  std::string type;        // the "scene" value: a registry row's name (scenes/SceneTypes.cpp)
  const SceneType* scene_type = nullptr;  // that row (the registry outlives every spec)
  std::string description;
  std::vector<Material> materials;
  InteractionTable interactions;
  std::optional<MoistureSpec> moisture;
  std::vector<MoistureParameter> moisture_parameters;
  std::vector<std::optional<SwollenGrain>> swollen;   // per material: the swelling-bed model's result
  double radius_factor(int m) const { return m < int(swollen.size()) && swollen[m] ? swollen[m]->radius_factor : 1.0; }
  double modulus_factor(int m) const { return m < int(swollen.size()) && swollen[m] ? swollen[m]->modulus_factor : 1.0; }
  std::vector<std::string> moisture_record;           // "path = value used" lines
  std::string contact_model = "hertz_mindlin", rolling_model = "none";
  ContactOptions contact_options;  // clip_attractive_normal_force, tangential_cap
  Vec3 gravity{0, 0, -9.81};
  // Plane strain (the 2D papers' discs): particles move in the x-z plane and turn about y only.
  bool plane_strain = false;

  // Particles: generated, or read from a CSV file. An insertion of clumps places clump_shapes[k]
  // (insertion_clump[k] >= 0) in its bounding spheres.
  std::vector<InsertionSpec> insertions;
  std::vector<int> insertion_clump;
  std::vector<ClumpShape> clump_shapes;
  std::string particle_file;
  // Particles given one by one in the scene (an impact or verification scene): "particles": {"list": [...]}.
  struct ListedParticle {
    Vec3 x, v, w;
    double radius = 0;
    int material = 0;
    bool fixed = false;
  };
  std::vector<ListedParticle> listed_particles;
  int particle_file_material = 0;  // -1: the file's material column names each row's
  std::optional<GranuleSource> granule;
  std::optional<GranuleBedSpec> granule_bed;

  std::vector<Wall> walls;
  // Shear cells (walls of type "shear_cell"): a cylindrical cell's diameter, or a box's length
  // along the shear (x), and the cross-section the stresses are forces over.
  struct ShearCell {
    std::string name;
    bool box = false;
    double length = 0;  // [m]
    double area = 0;    // pi D^2 / 4, or a box's length x depth [m^2]
  };
  std::vector<ShearCell> shear_cells;

  // Solid bonds, from a file (paths are relative to the scene file).
  std::vector<BondMaterial> bond_materials;
  std::string bond_model;  // "elastic" or "elastic_plastic"; empty: no bonds
  bool contact_between_bonded = true;  // /bonds/contact_between_bonded (System::contact_between_bonded)
  std::string bond_file;
  int bond_file_material = 0;
  std::optional<BondSpec> bond_generate;  // bonds between neighbours of a generated granule

  // Time step: absolute, or a fraction of the critical step.
  double dt = 0;
  double dt_fraction = 0.2;
  bool allow_large_time_step = false;
  double impact_speed = 0;  // expected largest relative speed [m/s] (0: estimated)

  double mass_scale = 1;     // particle masses x this (time step x its square root)

  double skin = 0;           // [m] (0: from skin_fraction)
  double skin_fraction = 0.2;  // of the largest particle diameter

  // "accuracy": an error budget met by the cheapest measured setting (core/run/AccuracyRules.hpp);
  // the knobs it set are already in mass_scale, dt_fraction and skin_fraction.
  struct AccuracyChoice {
    AccuracyBudget budget;
    AccuracyPick pick;
    std::string rules_file, measured_on;
    double reference_wall_s = 0, reference_steps = 0, window_lo = 0, window_hi = 0, also_lo = 0, also_hi = 0;
    std::vector<std::string> applied;   // the knobs the budget set ("/mass_scaling/factor = 400")
    std::vector<std::string> explicit_;  // the knobs the scene set itself, which win
  };
  std::optional<AccuracyChoice> accuracy;

  double max_overlap_fraction = 0.25;  // monitor: overlap / smaller radius
  long monitor_every = 50;              // steps

  double series_interval = 0;      // [s] (0: about 1000 rows)
  double snapshot_interval = 0;    // [s] (0: only first and last)
  double progress_interval = 2.0;  // wall-clock seconds between progress lines
  ExtraSeries extra_series;        // output.wall_forces, output.track_particles

  // The scene type's own section ("die_pressing": {...}), read by its registry row's reader
  // (scenes/SceneTypes.cpp); null for a type without one ("generic").
  std::shared_ptr<const SceneSection> section;
  template <class T>
  const T& section_as() const {
    const T* t = dynamic_cast<const T*>(section.get());
    if (!t) throw std::logic_error("scene \"" + type + "\": its section is not of the type its controller expects");
    return *t;
  }
};

// Reads and validates a scene file with the scene types of `types` (the registry, scenes/SceneTypes.hpp,
// which also offers these two with the registry filled in). Throws SceneError listing every problem.
SceneSpec read_scene(const std::string& path, SceneTypes types);
SceneSpec read_scene_text(const std::string& text, const std::string& name, SceneTypes types);

}  // namespace gp
