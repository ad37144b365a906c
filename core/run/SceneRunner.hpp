// SceneRunner: builds a System from a SceneSpec, checks the time step, and runs the scene with
// progress lines, a stability monitor, and output. Exit codes: 0 success, 2 bad input, 3 unstable.
#pragma once
#include <map>
#include <memory>
#include <vector>
#include <ostream>
#include <string>

#include "core/engine/BondKernel.hpp"
#include "core/engine/ForceKernel.hpp"
#include "core/run/SceneController.hpp"
#include "core/run/SceneSpec.hpp"
#include "core/engine/TimeStep.hpp"
#include "generators/GranulePlacement.hpp"
#include "generators/GranuleTemplate.hpp"
#include "core/run/BuiltScene.hpp"

namespace gp {

// A rough cost model for this machine, from the benchmark: time per step = particles / rate +
// bonds / rate.
struct CostModel {
  double particle_steps_per_s = 0, bond_updates_per_s = 0;
};
CostModel estimated_cost(int threads);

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
  double checkpoint_every_s = 0;  // wall-clock seconds between checkpoints (0: only on a signal)
  long stop_at_step = -1;         // write a checkpoint and stop after this step (tests, diagnostics)
  // Resume only: a new overlap limit for the stability monitor (< 0: the scene's). The monitor
  // only watches; the dynamics do not change, so a run stopped on the limit can go on past it.
  double max_overlap = -1;
};

// Exit codes of a run: 0 done, 2 bad input, 3 unstable, 4 stopped at --stop-at-step with a
// checkpoint, 128 + signal number when SIGINT or SIGTERM stopped it (checkpoint written).
inline constexpr int kExitStoppedAtStep = 4;

// SIGINT and SIGTERM ask a running scene to write a checkpoint and results, then stop; a second
// signal kills at once (the files of the last flush stay whole).
void install_stop_signals();
// The stop signal received since then (0: none): a sweep's worker starts no further run after one.
int stop_signal_received();

struct RunOutcome {
  int exit_code = 0;
  std::string diagnosis;
  double wall_seconds = 0;
  std::map<std::string, double> summary;  // what went into /summary
  std::vector<std::string> columns;       // the series (as in /series)
  std::vector<std::vector<double>> rows;
};

struct Checkpoint;
// Runs a built scene; with `from`, continues the run saved in that checkpoint (its state already
// restored into b by resume_run).
RunOutcome run_scene(const SceneSpec& spec, BuiltScene& b, const RunOptions& opt, std::ostream& log,
                     const Checkpoint* from = nullptr);

// Continues the run whose checkpoint is DIR/checkpoint.h5, writing into DIR. threads <= 0: the
// checkpoint's thread count (bit-for-bit continuation); checkpoint_every_s < 0: the checkpoint's.
// types: the scene types' registry (scenes/SceneTypes.hpp: scene_types()), which reads the
// checkpoint's scene and makes its controller.
RunOutcome resume_run(const std::string& dir, RunOptions opt, int threads, SceneTypes types, std::ostream& log);


}  // namespace gp
