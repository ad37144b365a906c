// granupress command line: run, check, generate-granule, sweep, plot, render, bench, fit-law, reproduce-laws,
// export-surrogate, calibrate.
#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <memory>

#include <omp.h>

#include "Version.hpp"
#include "core/study/Benchmark.hpp"
#include "core/study/Calibration.hpp"
#include "core/io/Checkpoint.hpp"
#include "core/cli/FitCommand.hpp"
#include "core/io/JsonReader.hpp"
#include "core/analysis/PlotScript.hpp"
#include "core/analysis/RenderScript.hpp"
#include "core/run/SceneRunner.hpp"
#include "core/analysis/Surrogate.hpp"
#include "core/study/Sweep.hpp"
#include "core/io/GranuleTemplateFile.hpp"
#include "scenes/SceneTypes.hpp"

namespace {

enum Exit { kOk = 0, kOther = 1, kBadInput = 2, kUnstable = 3 };

// One subcommand: declared on the app with its options, and what it does once parsed. Each add_*
// below is one command; main declares them all, parses, and runs the one given.
struct Command {
  CLI::App* app;
  std::function<int()> run;
};

// Options shared by run and resume.
struct RunFlags {
  int threads = 0;
  bool quiet = false;
  std::string checkpoint_every;
  long stop_at_step = -1;
  // --checkpoint-every in seconds (0: none; `unset` when it was not given); throws on a bad value.
  double checkpoint_seconds(double unset) const {
    return checkpoint_every.empty() ? unset : gp::parse_duration_seconds(checkpoint_every);
  }
};

Command add_run(CLI::App& app, RunFlags& f) {
  auto scene = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("out");
  auto* run = app.add_subcommand("run", "Run a scene file.");
  run->add_option("scene", *scene, "Scene file (JSON)")->required();
  run->add_option("--out", *out, "Output folder (results.h5, series.csv, snapshots.xdmf)")->capture_default_str();
  run->add_option("--threads", f.threads, "OpenMP threads (default: all cores)");
  run->add_flag("--quiet", f.quiet, "No progress lines");
  run->add_option("--checkpoint-every", f.checkpoint_every,
                  "Write OUT/checkpoint.h5 this often (wall clock: 30s, 10m, 2h); SIGINT/SIGTERM always write one");
  run->add_option("--stop-at-step", f.stop_at_step, "Write a checkpoint after this step and stop (exit code 4)")
      ->check(CLI::Range(0L, 1L << 62));
  return {run, [scene, out, &f] {
            const gp::SceneSpec spec = gp::read_scene(*scene);
            gp::BuiltScene b = gp::build_scene(spec, gp::make_scene_controller(spec));
            gp::describe(spec, b, std::cout, gp::estimated_cost(omp_get_max_threads()));
            gp::RunOptions opt;
            opt.out_dir = *out;
            opt.quiet = f.quiet;
            opt.checkpoint_every_s = f.checkpoint_seconds(0);
            opt.stop_at_step = f.stop_at_step;
            gp::install_stop_signals();
            return gp::run_scene(spec, b, opt, std::cout).exit_code;
          }};
}

Command add_resume(CLI::App& app, RunFlags& f) {
  auto dir = std::make_shared<std::string>();
  auto max_overlap = std::make_shared<double>(-1);
  auto* resume = app.add_subcommand("resume", "Continue a run from DIR/checkpoint.h5 (written by --checkpoint-every, Ctrl-C "
                                              "or SIGTERM), into the same folder.");
  resume->add_option("dir", *dir, "The run's output folder")->required();
  resume->add_option("--threads", f.threads, "OpenMP threads (default: the run's own, which continues it bit for bit)");
  resume->add_option("--checkpoint-every", f.checkpoint_every, "Checkpoint interval (default: the run's own)");
  resume->add_option("--stop-at-step", f.stop_at_step, "Write a checkpoint after this step and stop (exit code 4)")
      ->check(CLI::Range(0L, 1L << 62));
  resume->add_flag("--quiet", f.quiet, "No progress lines");
  resume->add_option("--max-overlap", *max_overlap, "A new overlap limit for the stability monitor (fraction of the smaller "
                                                   "radius; the dynamics do not change), e.g. to go on past a stop on the limit")
      ->check(CLI::Range(0.0, 1.0));
  return {resume, [dir, max_overlap, &f] {
            gp::RunOptions opt;
            opt.quiet = f.quiet;
            opt.checkpoint_every_s = f.checkpoint_seconds(-1);
            opt.stop_at_step = f.stop_at_step;
            opt.max_overlap = *max_overlap;
            gp::install_stop_signals();
            return gp::resume_run(*dir, opt, f.threads, gp::scene_types(), std::cout).exit_code;
          }};
}

Command add_check(CLI::App& app, RunFlags& f) {
  auto scene = std::make_shared<std::string>();
  auto* check = app.add_subcommand("check", "Validate a scene and print what the run will be (counts, models, time steps, cost).");
  check->add_option("scene", *scene, "Scene file (JSON)")->required();
  check->add_option("--threads", f.threads, "OpenMP threads assumed for the estimate");
  return {check, [scene] {
            const gp::SceneSpec spec = gp::read_scene(*scene);
            gp::BuiltScene b = gp::build_scene(spec, gp::make_scene_controller(spec));
            gp::describe(spec, b, std::cout, gp::estimated_cost(omp_get_max_threads()));
            std::cout << "ok: the scene is valid\n";
            return int(kOk);
          }};
}

Command add_generate_granule(CLI::App& app) {
  auto scene = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("granule.h5");
  auto* gen = app.add_subcommand("generate-granule",
                                 "Generate the granule of a scene file (packing and bonds) and save it as an HDF5 template.");
  gen->add_option("scene", *scene, "Scene file whose /particles/granule and /bonds/generate describe the granule")->required();
  gen->add_option("--out", *out, "Template file to write")->capture_default_str();
  return {gen, [scene, out] {
            const gp::SceneSpec spec = gp::read_scene(*scene);
            if (!spec.granule || !spec.granule->generate) throw gp::SceneError(*scene + ": /particles: no \"granule\" to generate\n");
            std::vector<std::string> info;
            const gp::GranuleTemplate t = gp::make_granule_type(*spec.granule, spec, info);
            std::cout << t.report;
            gp::save_granule_template(*out, t);
            std::cout << "granule template written to " << *out << " (" << t.r.size() << " particles, " << t.bonds.size()
                      << " bonds)\n";
            return int(kOk);
          }};
}

Command add_sweep(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto so = std::make_shared<gp::SweepOptions>();
  auto* sweep = app.add_subcommand("sweep", "Run a base scene many times with parameters replaced (a sweep file), in parallel; "
                                            "gather the results in DIR/sweep.csv and DIR/sweep.h5. Under mpirun the runs are "
                                            "spread over the MPI ranks.");
  sweep->add_option("sweep", *file, "Sweep file (JSON)")->required();
  sweep->add_option("--out", so->out_dir, "Output folder (sweep.csv, sweep.h5, run_<k>/ for each run)")->required();
  sweep->add_option("--processes", so->processes, "Worker processes without MPI (default: cores / threads_per_run)")
      ->check(CLI::Range(1, 4096));
  return {sweep, [file, so] {
            // SIGINT / SIGTERM: each run under way writes its checkpoint (resume it with granupress
            // resume DIR/run_<k>); the workers inherit the handlers.
            gp::install_stop_signals();
            return gp::run_sweep(gp::read_sweep(*file), *so, std::cout);  // exit code 1 when a run failed
          }};
}

Command add_plot(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto* plot = app.add_subcommand("plot", "Write PNG figures of a run's results.h5 (stress-strain, density and porosity, bonds, "
                                          "quasi-static checks, every series) or of a sweep's sweep.h5 (curves by parameter, "
                                          "density and porosity at 25 MPa against moisture). Needs python3-matplotlib, python3-h5py.");
  plot->add_option("file", *file, "results.h5 or sweep.h5")->required();
  plot->add_option("--out", *out, "Folder for the PNGs (default: the file's folder)");
  return {plot, [file, out] { return gp::run_plot_script(*file, *out); }};
}

Command add_render(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto rdo = std::make_shared<gp::RenderOptions>();
  auto* render = app.add_subcommand("render", "Draw the first and the last snapshot of a run (DIR/snapshots.xdmf) to "
                                              "snapshot_first.png and snapshot_last.png: particles as spheres coloured by "
                                              "granule. Needs ParaView's pvpython (Debian 'paraview') and, without a display, 'xvfb'.");
  render->add_option("dir", *dir, "The run's output folder (holds snapshots.xdmf)")->required();
  render->add_option("--out", rdo->out_dir, "Folder for the PNGs (default: DIR)");
  render->add_flag("--bonds", rdo->bonds, "Also draw the intact bonds as lines");
  render->add_option("--color-by", rdo->color_by, "Particle array to colour by")
      ->check(CLI::IsMember({"granule", "material", "radius_m", "velocity_m_s", "angular_velocity_rad_s", "id", "intact_bonds"}))
      ->capture_default_str();
  render->add_option("--width", rdo->width, "Image width in pixels")->check(CLI::Range(64, 4096))->capture_default_str();
  render->add_option("--height", rdo->height, "Image height in pixels")->check(CLI::Range(64, 4096))->capture_default_str();
  return {render, [dir, rdo] { return gp::run_render_script(*dir, *rdo); }};
}

Command add_bench(CLI::App& app) {
  auto bo = std::make_shared<gp::BenchOptions>();
  auto* bench = app.add_subcommand("bench", "Time the compression of a dense die bed: particle-steps/s and contact-updates/s.");
  bench->add_option("--particles", bo->particles, "Number of spheres")->capture_default_str();
  bench->add_option("--steps", bo->steps, "Timed steps per repeat")->capture_default_str();
  bench->add_option("--repeats", bo->repeats, "Repeats (the median is reported)")->capture_default_str();
  bench->add_option("--bed", bo->bed_cache, "Settled bed CSV: loaded if it exists, else created and saved there")->capture_default_str();
  bench->add_option("--lammps-data", bo->lammps_data, "Also write the settled bed as a LIGGGHTS data file");
  bench->add_option("--bond-copies", bo->bond_copies, "Granule copies in the out-of-cache bond set (0: none)")->capture_default_str()->check(CLI::Range(0, 1000));
  bench->add_option("--threads", bo->thread_counts, "Thread counts to time (default: 1 and all)");
  bench->add_option("--what", bo->what, "contacts, bonds, stream (memory bandwidth) or all")->check(CLI::IsMember({"contacts", "bonds", "stream", "all"}))->capture_default_str();
  return {bench, [bo] { return gp::run_benchmark(*bo, std::cout); }};
}

Command add_fit_law(CLI::App& app) {
  auto fo = std::make_shared<gp::FitLawOptions>();
  auto no_plot = std::make_shared<bool>(false);
  auto* fit = app.add_subcommand("fit-law", "Fit y = a exp(b x) to points of a sweep (sweep.h5) or a CSV, with standard errors, R² and "
                                            "prediction bounds, and the linear-in-log fit as a check; or Heckel / Kawakita to one "
                                            "run's pressing curve (results.h5). Writes fit_<y>.json and a PNG.");
  fit->add_option("input", fo->input, "sweep.h5 or CSV (exponential), results.h5 (heckel, kawakita)")->required();
  fit->add_option("--x", fo->x, "x column: a sweep parameter (e.g. /moisture/value_percent) or summary key; 'moisture' means "
                                "moisture_percent")->capture_default_str();
  fit->add_option("--y", fo->y, "y column; 'green_density' means green_density_wet_at_25MPa_kg_m3, 'porosity' porosity_at_25MPa")
      ->capture_default_str();
  fit->add_option("--law", fo->law, "exponential, heckel, kawakita, yield_locus (a direct shear sweep: tau = C + sigma tan phi; "
                                    "x and y default to normal_stress_Pa and shear_stress_at_reading_Pa), or beverloo (a silo sweep "
                                    "over orifice sizes: W = C rho_b sqrt(g) (D - k d)^n; x and y default to orifice_m and "
                                    "discharge_rate_kg_s)")
      ->check(CLI::IsMember({"exponential", "heckel", "kawakita", "yield_locus", "beverloo"}))
      ->capture_default_str();
  fit->add_option("--level", fo->level, "Level of the prediction bounds")->check(CLI::Range(0.5, 0.9999))->capture_default_str();
  fit->add_option("--scale", fo->scale, "Multiply y by this first (0.001: kg/m³ to g/cm³; 100: fraction to %)")->capture_default_str();
  fit->add_option("--p-min", fo->p_min_Pa, "Heckel/Kawakita: lowest pressure fitted [Pa] (default 10 % of the peak)");
  fit->add_option("--p-max", fo->p_max_Pa, "Heckel/Kawakita: highest pressure fitted [Pa] (default the peak)");
  fit->add_option("--out", fo->out_dir, "Folder for fit_<y>.json and the PNG (default: the input's folder)");
  fit->add_option("--group", fo->group, "yield_locus: one locus per value of this column (e.g. moisture), "
                                        "written as fit_yield_locus_<value>.json");
  fit->add_option("--beverloo-k", fo->beverloo_k, "beverloo: k of D - k d when the exponent is fitted")->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  fit->add_option("--beverloo-n", fo->beverloo_n, "beverloo: the exponent when k is fitted (2.5 for a circular orifice, 1.5 for a slot)")
      ->check(CLI::Range(0.5, 5.0))->capture_default_str();
  fit->add_flag("--no-plot", *no_plot, "Do not draw the PNG");
  return {fit, [fo, no_plot] {
            fo->plot = !*no_plot;
            return gp::fit_law_command(*fo, std::cout);
          }};
}

Command add_reproduce_laws(CLI::App& app) {
  auto ro = std::make_shared<gp::ReproduceLawsOptions>();
  auto* repro = app.add_subcommand("reproduce-laws", "Run the porcelain moisture sweep (or reuse OUT/sweep.h5 made by the same "
                                                     "files), fit the paper's Table 3 laws for green density and porosity at "
                                                     "25 MPa, and print ours beside the paper's.");
  repro->add_option("--sweep", ro->sweep_file, "Sweep file (default: scenes/porcelain/bulk_moisture_sweep.json, the bulk bed; scenes/porcelain/moisture_sweep.json is the paper's thin bed)");
  repro->add_option("--out", ro->out_dir, "Output folder")->capture_default_str();
  repro->add_option("--processes", ro->processes, "Worker processes for the sweep")->check(CLI::Range(1, 4096));
  return {repro, [ro] { return gp::reproduce_laws_command(*ro, std::cout); }};
}

Command add_export_surrogate(CLI::App& app) {
  auto xo = std::make_shared<gp::SurrogateOptions>();
  auto* xs = app.add_subcommand("export-surrogate", "Export green density and porosity against moisture (and pressing pressure) "
                                                    "from a moisture sweep for flowsheet simulators: surrogate.json, a Dyssol "
                                                    "script fragment, a CSV table and a C header.");
  xs->add_option("sweep", xo->sweep_file, "sweep.h5 of a moisture sweep")->required();
  xs->add_option("--out", xo->out_dir, "Output folder")->required();
  xs->add_option("--pressures", xo->pressures_Pa, "Pressing pressures to tabulate [Pa] (default: a set every run reached)")
      ->delimiter(',');
  xs->add_option("--dyssol-unit", xo->dyssol_unit_name, "Unit name the Dyssol script lines refer to")->capture_default_str();
  return {xs, [xo] {
            gp::export_surrogate(*xo, std::cout);
            return int(kOk);
          }};
}

Command add_calibrate(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto co = std::make_shared<gp::CalibrationOptions>();
  auto* calib = app.add_subcommand("calibrate", "Fit bond and friction parameters of a base scene to measured stress-strain "
                                                "curves (NLopt BOBYQA over full runs, each curve's runs in parallel); every "
                                                "evaluation is logged in OUT/calibration.h5, and running again resumes.");
  calib->add_option("calibration", *file, "Calibration file (JSON)")->required();
  calib->add_option("--out", co->out_dir, "Output folder (calibration.h5, calibration.json, calibration.png)")->required();
  calib->add_option("--processes", co->processes, "Worker processes (default: cores / threads_per_run)")->check(CLI::Range(1, 4096));
  calib->add_option("--max-evaluations", co->max_evaluations, "Stop after this many evaluations (overrides the file; resume later)")
      ->check(CLI::Range(1, 100000));
  calib->add_flag("--no-plot", [co](std::int64_t) { co->plot = false; }, "Do not draw the PNG");
  return {calib, [file, co] { return gp::run_calibration(gp::read_calibration(*file), *co, std::cout); }};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granupress: discrete element simulation of granule compaction in a die.\n"
               "Exit codes: 0 success, 2 bad input, 3 run stopped because it went unstable, 4 stopped at --stop-at-step "
               "(checkpoint written), 130/143 stopped by SIGINT/SIGTERM (checkpoint written), 1 anything else."};
  app.set_version_flag("--version", std::string("granupress ") + gp::kVersion + " (" + gp::kGitCommit + ")");
  app.require_subcommand(1);
  RunFlags flags;
  const std::vector<Command> commands{add_run(app, flags),     add_resume(app, flags),   add_check(app, flags),
                                      add_generate_granule(app), add_sweep(app),          add_plot(app),
                                      add_render(app),           add_bench(app),          add_fit_law(app),
                                      add_reproduce_laws(app),   add_export_surrogate(app), add_calibrate(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kBadInput;
  }
  if (flags.threads > 0) omp_set_num_threads(flags.threads);
  try {
    flags.checkpoint_seconds(0);
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: --checkpoint-every " << e.what() << "\n";
    return kBadInput;
  }
  try {
    for (const Command& c : commands)
      if (*c.app) return c.run();
  } catch (const gp::SceneError& e) {
    std::cerr << "error: invalid input\n" << e.what();
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kOther;
  }
  return kOther;
}
