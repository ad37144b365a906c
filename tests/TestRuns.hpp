// Running a built scene inside a test: quietly, into a folder, requiring that it finishes.
#pragma once
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>

#include "core/run/SceneRunner.hpp"

namespace gp::test {

inline RunOutcome run_quietly(const SceneSpec& spec, BuiltScene& b, const std::string& out_dir) {
  RunOptions opt;
  opt.out_dir = out_dir;
  opt.quiet = true;
  std::ostringstream log;
  RunOutcome r = run_scene(spec, b, opt, log);
  INFO(log.str());
  REQUIRE(r.exit_code == 0);
  return r;
}

// A run of `spec` stopped half-way between the first series row of phase `phase` (or later) and the
// end of `whole` (the same scene run without a stop, on one thread, its series in whole.rows), then
// resumed: the series must be whole's bit for bit. The time step is constant, so steps are
// proportional to time. Column 0 is the time, column 1 the phase; phase < 0 (a scene type with one
// phase and no phase column): stopped half-way through the whole run.
inline void check_resumes_bit_for_bit(const SceneSpec& spec, const RunOutcome& whole, double phase, const std::string& out_dir,
                                      SceneTypes types) {
  double t_phase = phase < 0 ? 0.0 : -1.0;
  for (const auto& row : whole.rows)
    if (phase >= 0 && row[1] >= phase && t_phase < 0) t_phase = row[0];
  REQUIRE(t_phase >= 0);
  const double t_end = whole.rows.back()[0];
  BuiltScene b = build_scene(spec, spec.scene_type->make(spec));
  RunOptions opt;
  opt.out_dir = out_dir;
  std::filesystem::remove_all(opt.out_dir);
  opt.quiet = true;
  opt.stop_at_step = long(whole.summary.at("steps") * (t_phase + 0.5 * (t_end - t_phase)) / t_end);
  std::ostringstream log;
  REQUIRE(run_scene(spec, b, opt, log).exit_code == kExitStoppedAtStep);
  RunOptions again;
  again.quiet = true;
  again.checkpoint_every_s = -1;
  const RunOutcome r = resume_run(opt.out_dir, again, 1, types, log);
  INFO(log.str());
  REQUIRE(r.exit_code == 0);
  REQUIRE(r.rows.size() == whole.rows.size());
  for (std::size_t i = 0; i < r.rows.size(); ++i)
    for (std::size_t c = 0; c < r.rows[i].size(); ++c) {
      const double x = r.rows[i][c], y = whole.rows[i][c];
      if (std::isnan(x) && std::isnan(y)) continue;
      INFO("row " << i << ", " << r.columns[c]);
      REQUIRE(std::memcmp(&x, &y, sizeof x) == 0);
    }
}

}  // namespace gp::test
