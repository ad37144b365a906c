// Calibration: bond and friction parameters fitted to measured stress-strain curves and/or measured
// values of a run's summary (e.g. the green density and porosity after unloading) by a
// derivative-free bounded optimizer (NLopt BOBYQA) over full scene runs. Each evaluation runs the
// base scene once per measured curve (at that curve's moisture), in parallel worker processes as a
// sweep does (and once per measured summary point); every evaluation is logged to OUT/calibration.h5, so an interrupted calibration
// resumes without redoing work. The format is in scenes/README.md ("Calibration").
#pragma once
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "core/io/JsonReader.hpp"

namespace gp {

struct CalibrationParameter {
  std::string name;                 // for tables and plots
  std::vector<std::string> paths;   // JSON pointers into the base scene, all set to the value
  double min = 0, max = 0, start = 0;
  bool log_scale = false;           // searched in ln x (for strengths and moduli spanning decades)
};

struct MeasuredCurve {
  std::string file;                   // CSV: strain [-], stress [Pa]
  std::vector<double> strain, stress_Pa;
  bool has_moisture = false;
  double moisture_percent = 0;        // set in the scene's /moisture/value_percent for this curve
  double weight = 1;
};

// Measured values of one run's summary (keys as the run's summary prints them, e.g.
// green_density_wet_after_unloading_kg_m3), at one moisture: the green body's density and porosity.
struct MeasuredPoint {
  std::vector<std::string> keys;
  std::vector<double> values;        // measured, same order as keys (finite, not 0)
  bool has_moisture = false;
  double moisture_percent = 0;
  double weight = 1;                 // of each value, as one measured point of a curve
  // Changes to the base scene for this target's run only ("set": {pointer: value}): another fill's
  // seed, so that several targets measure one value over several fills and the fit sees their mean.
  std::vector<std::pair<std::string, json>> set;
};

struct CalibrationSpec {
  std::string file, text;
  std::string base_file, base_text;  // base_text: the base scene as run (includes resolved, "set" applied)
  json base;
  std::vector<CalibrationParameter> parameters;
  std::vector<MeasuredCurve> curves;
  std::vector<MeasuredPoint> targets;  // "targets": one run per evaluation each
  double window_lo = 0.15, window_hi = 0.35;  // strain window fitted (the paper: 15-35 %)
  int max_evaluations = 60;
  double x_tolerance = 1e-3;          // on the parameters scaled to [0, 1]
  double initial_step = 0.1;          // the same scale
  double sensitivity_step = 0.02;     // the same scale, central differences around the optimum
  int threads_per_run = 1;
};

// Reads and validates a calibration file; throws SceneError listing every problem with the file,
// the field and the allowed range.
CalibrationSpec read_calibration(const std::string& path);

// RMS over the measured points in the window of the weighted relative stress error
// (sim - meas) / meas; the simulated curve (loading branch) is interpolated at the measured strains.
// A simulated curve that ends before the window does counts its missing points as error 1.
double curve_objective(const std::vector<double>& sim_strain, const std::vector<double>& sim_stress,
                       const MeasuredCurve& m, double lo, double hi, double& weight_sum);

// The weighted squared relative errors (sim - meas) / meas of a point's values, summed, with
// their weights added to weight_sum. A value the summary lacks, or not finite, counts as error 1.
double target_objective(const std::map<std::string, double>& summary, const MeasuredPoint& m, double& weight_sum);

struct CalibrationOptions {
  std::string out_dir;
  int processes = 0;          // worker processes (0: cores / threads_per_run)
  int max_evaluations = 0;    // overrides the file's when > 0 (e.g. to stop early and resume later)
  bool plot = true;
};

// Runs (or resumes) the calibration. Returns 0 on success, 2 for bad input, 1 when it could not
// finish (the log keeps everything done).
int run_calibration(const CalibrationSpec& spec, const CalibrationOptions& opt, std::ostream& out);

}  // namespace gp
