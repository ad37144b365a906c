// SceneSpec: everything a scene file says, after validation, in SI units. Plain data.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/run/ExtraSeries.hpp"
#include "core/run/AccuracyRules.hpp"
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

// The experiment a die-pressing scene models: its measured laws y = a exp(b w) (w in wt.%, wet
// basis) for the green density and the porosity at a pressure (the porcelain paper's Table 3, in
// data/porcelain/), printed beside the run's own results.
struct CompactionReference {
  double pressure = 0;                  // [Pa]
  double density_a = 0, density_b = 0;  // wet green density [g/cm^3]
  double porosity_a = 0, porosity_b = 0;  // porosity [%]
  double w_wet_percent = 0;             // the scene's moisture, wet basis [wt.%]
};

struct DiePressingSpec {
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
  // Undrained pore water (models/PoreWater.hpp): once the air is gone the water carries load and the
  // punch stress is the grains' plus the pore pressure. Off: the grains alone, however full the pores.
  bool pore_water = true;
  double water_bulk_modulus = 2.2e9;  // [Pa]
  double water_density = 1000;        // [kg/m^3]
  std::optional<CompactionReference> experiment;
};

// Confined uniaxial compression in a rectangular box (the rapeseed paper): grains settle, the lid
// (the box's top plane) moves down at constant speed until its pressure reaches the reference, then
// moves back up. Lateral pressure is read on the box's faces normal to `lateral_axis`.
struct ConfinedCompressionSpec {
  std::string box;                 // name of a "box" wall: its planes box/x-, ..., box/z+ (the lid)
  SettleSpec settle;                // (no gravity factor)
  double lid_speed = 0.05;         // [m/s]
  double reference_pressure = 1e5; // [Pa]
  bool unload = true;
  int lateral_axis = 0;            // 0: the x faces (the large faces of the paper's thin box), 1: y
  std::vector<double> report_pressures{25e3, 50e3, 75e3, 100e3};  // summary: E and k at these [Pa]
  double window_fraction = 0.1;    // local fits over +- this x the reference pressure
};

// Jenike direct shear (wheat: Sarnavi et al. 2013; biomass: Przywara et al. 2024) in a "shear_cell" wall: the grains settle,
// the lid is lowered onto them and holds the consolidation stress by servo control, the upper ring
// and the lid are optionally pre-sheared at that stress, the lid then holds the shear test's normal
// stress, and the upper ring and lid move sideways at constant speed. One normal stress per run; a
// sweep over normal_stress_Pa gives the yield locus (granupress fit-law --law yield_locus).
struct DirectShearSpec {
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

struct CrushSpec {
  std::string bottom, top;     // plate wall names
  double plate_speed = 0.1;    // top plate speed [m/s]
  double max_displacement = 0; // stop when the top plate has moved this far [m]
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

struct SiloDischargeSpec {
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
};

struct SceneSpec {
  std::string file;        // where it came from
  std::string text;        // the scene file as given, or with its $includes resolved (provenance, checkpoints)
  std::string type;        // "die_pressing" or "generic"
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

  double stop_time = 0;    // generic scenes: simulated time [s]

  double max_overlap_fraction = 0.25;  // monitor: overlap / smaller radius
  long monitor_every = 50;              // steps

  double series_interval = 0;      // [s] (0: about 1000 rows)
  double snapshot_interval = 0;    // [s] (0: only first and last)
  double progress_interval = 2.0;  // wall-clock seconds between progress lines
  ExtraSeries extra_series;        // output.wall_forces, output.track_particles

  std::optional<DiePressingSpec> die_pressing;
  std::optional<CrushSpec> crush;
  std::optional<ConfinedCompressionSpec> confined;
  std::optional<DirectShearSpec> direct_shear;
  std::optional<SiloDischargeSpec> silo;
};

// Reads and validates a scene file. Throws SceneError listing every problem.
SceneSpec read_scene(const std::string& path);
SceneSpec read_scene_text(const std::string& text, const std::string& name);

}  // namespace gp
