// granupress command line: run, check, generate-granule, sweep, plot, bench.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <sys/wait.h>

#include <omp.h>

#include "Version.hpp"
#include "core/Benchmark.hpp"
#include "core/JsonReader.hpp"
#include "core/SceneRunner.hpp"
#include "core/Sweep.hpp"
#include "generators/GranuleTemplate.hpp"
#include "scenes/SceneTypes.hpp"

namespace {

enum Exit { kOk = 0, kOther = 1, kBadInput = 2, kUnstable = 3 };

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granupress: discrete element simulation of granule compaction in a die.\n"
               "Exit codes: 0 success, 2 bad input, 3 run stopped because it went unstable, 1 anything else."};
  app.set_version_flag("--version", std::string("granupress ") + gp::kVersion + " (" + gp::kGitCommit + ")");
  app.require_subcommand(1);

  std::string scene, out = "out";
  int threads = 0;
  bool quiet = false;
  auto* run = app.add_subcommand("run", "Run a scene file.");
  run->add_option("scene", scene, "Scene file (JSON)")->required();
  run->add_option("--out", out, "Output folder (results.h5, series.csv, snapshots.xdmf)")->capture_default_str();
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)");
  run->add_flag("--quiet", quiet, "No progress lines");

  auto* check = app.add_subcommand("check", "Validate a scene and print what the run will be (counts, models, time steps, cost).");
  check->add_option("scene", scene, "Scene file (JSON)")->required();
  check->add_option("--threads", threads, "OpenMP threads assumed for the estimate");

  std::string granule_out = "granule.h5";
  auto* gen = app.add_subcommand("generate-granule",
                                 "Generate the granule of a scene file (packing and bonds) and save it as an HDF5 template.");
  gen->add_option("scene", scene, "Scene file whose /particles/granule and /bonds/generate describe the granule")->required();
  gen->add_option("--out", granule_out, "Template file to write")->capture_default_str();

  std::string sweep_file;
  gp::SweepOptions so;
  auto* sweep = app.add_subcommand("sweep", "Run a base scene many times with parameters replaced (a sweep file), in parallel; "
                                            "gather the results in DIR/sweep.csv and DIR/sweep.h5. Under mpirun the runs are "
                                            "spread over the MPI ranks.");
  sweep->add_option("sweep", sweep_file, "Sweep file (JSON)")->required();
  sweep->add_option("--out", so.out_dir, "Output folder (sweep.csv, sweep.h5, run_<k>/ for each run)")->required();
  sweep->add_option("--processes", so.processes, "Worker processes without MPI (default: cores / threads_per_run)")
      ->check(CLI::Range(1, 4096));

  std::string plot_file, plot_out;
  auto* plot = app.add_subcommand("plot", "Write PNG figures of a run's results.h5 (stress-strain, density and porosity, bonds, "
                                          "quasi-static checks, every series) or of a sweep's sweep.h5 (curves by parameter, "
                                          "density and porosity at 25 MPa against moisture). Needs python3-matplotlib, python3-h5py.");
  plot->add_option("file", plot_file, "results.h5 or sweep.h5")->required();
  plot->add_option("--out", plot_out, "Folder for the PNGs (default: the file's folder)");

  gp::BenchOptions bo;
  auto* bench = app.add_subcommand("bench", "Time the compression of a dense die bed: particle-steps/s and contact-updates/s.");
  bench->add_option("--particles", bo.particles, "Number of spheres")->capture_default_str();
  bench->add_option("--steps", bo.steps, "Timed steps per repeat")->capture_default_str();
  bench->add_option("--repeats", bo.repeats, "Repeats (the median is reported)")->capture_default_str();
  bench->add_option("--bed", bo.bed_cache, "Settled bed CSV: loaded if it exists, else created and saved there")->capture_default_str();
  bench->add_option("--lammps-data", bo.lammps_data, "Also write the settled bed as a LIGGGHTS data file");
  bench->add_option("--threads", bo.thread_counts, "Thread counts to time (default: 1 and all)");
  bench->add_option("--what", bo.what, "contacts, bonds or all")->check(CLI::IsMember({"contacts", "bonds", "all"}))->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kBadInput;
  }
  if (threads > 0) omp_set_num_threads(threads);

  try {
    if (*plot) {
      // The figures are drawn by the project's matplotlib script, core/plot.py (Debian's python3).
      const std::string py = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
      const std::string script = std::string(gp::kSourceDir) + "/core/plot.py";
      if (!std::filesystem::exists(script)) throw std::runtime_error("the plot script " + script + " is missing");
      auto quote = [](const std::string& a) {
        std::string q = "'";
        for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return q + "'";
      };
      std::string cmd = py + " " + quote(script) + " " + quote(plot_file);
      if (!plot_out.empty()) cmd += " --out " + quote(plot_out);
      const int rc = std::system(cmd.c_str());
      return rc == -1 ? kOther : WIFEXITED(rc) ? WEXITSTATUS(rc) : kOther;
    }
    if (*sweep) return gp::run_sweep(gp::read_sweep(sweep_file), so, std::cout);  // exit code 1 when a run failed
    if (*run || *check) {
      const gp::SceneSpec spec = gp::read_scene(scene);
      gp::BuiltScene b = gp::build_scene(spec, gp::make_scene_controller(spec));
      if (*check) {
        gp::describe(spec, b, std::cout, gp::estimated_cost(omp_get_max_threads()));
        std::cout << "ok: the scene is valid\n";
        return kOk;
      }
      gp::describe(spec, b, std::cout, gp::estimated_cost(omp_get_max_threads()));
      gp::RunOptions opt;
      opt.out_dir = out;
      opt.quiet = quiet;
      const gp::RunOutcome r = gp::run_scene(spec, b, opt, std::cout);
      return r.exit_code == 3 ? kUnstable : r.exit_code;
    }
    if (*bench) return gp::run_benchmark(bo, std::cout);
    if (*gen) {
      const gp::SceneSpec spec = gp::read_scene(scene);
      if (!spec.granule || !spec.granule->generate) throw gp::SceneError(scene + ": /particles: no \"granule\" to generate\n");
      std::vector<std::string> info;
      const gp::GranuleTemplate t = gp::make_granule_type(*spec.granule, spec, info);
      std::cout << t.report;
      gp::save_granule_template(granule_out, t);
      std::cout << "granule template written to " << granule_out << " (" << t.r.size() << " particles, " << t.bonds.size()
                << " bonds)\n";
      return kOk;
    }
  } catch (const gp::SceneError& e) {
    std::cerr << "error: invalid input\n" << e.what();
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kOther;
  }
  return kOther;
}
