// SceneRunner: builds a System from a SceneSpec, checks the time step, and runs the scene with
// progress lines, a stability monitor, and output. Exit codes: 0 success, 2 bad input, 3 unstable.
#pragma once
#include <map>
#include <memory>
#include <vector>
#include <ostream>
#include <string>

#include "core/BondKernel.hpp"
#include "core/ForceKernel.hpp"
#include "core/SceneController.hpp"
#include "core/SceneSpec.hpp"
#include "core/TimeStep.hpp"
#include "generators/GranulePlacement.hpp"
#include "generators/GranuleTemplate.hpp"

namespace gp {

// A rough cost model for this machine, from the benchmark: time per step = particles / rate +
// bonds / rate.
struct CostModel {
  double particle_steps_per_s = 0, bond_updates_per_s = 0;
};
CostModel estimated_cost(int threads);

struct BuiltScene {
  System sys;
  std::unique_ptr<ForceKernel> kernel;
  std::unique_ptr<BondKernel> bond_kernel;  // null in scenes without bonds
  std::unique_ptr<SceneController> controller;
  TimeStepReport ts;
  std::vector<std::string> warnings;
  std::vector<std::string> info;  // generator reports (packing, bonds), printed by check and run
  std::vector<PlacedGranule> granules;  // a granule bed: where each granule went
  std::vector<double> granule_moisture_percent;  // per granule, when the scene scatters moisture
};

// One granule type: generated (packing, then bonds if the scene generates them) or loaded from a
// template, centred on the origin, with scene material indices. Reports go to `info`.
GranuleTemplate make_granule_type(const GranuleSource& g, const SceneSpec& spec, std::vector<std::string>& info);

// Throws SceneError for input problems found only now (particle file, region too small, time step
// over the limit without "allow_large_time_step").
BuiltScene build_scene(const SceneSpec& spec, std::unique_ptr<SceneController> controller);

// Human-readable description of what a run will be (granupress check).
void describe(const SceneSpec& spec, const BuiltScene& b, std::ostream& out, const CostModel& est);

struct RunOptions {
  std::string out_dir = "out";
  bool quiet = false;
};

struct RunOutcome {
  int exit_code = 0;
  std::string diagnosis;
  double wall_seconds = 0;
  std::map<std::string, double> summary;  // what went into /summary
  std::vector<std::string> columns;       // the series (as in /series)
  std::vector<std::vector<double>> rows;
};

RunOutcome run_scene(const SceneSpec& spec, BuiltScene& b, const RunOptions& opt, std::ostream& log);


}  // namespace gp
