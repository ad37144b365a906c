#include "core/study/Calibration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <hdf5.h>
#include <nlopt.hpp>

#include "Version.hpp"
#include "core/analysis/FitLaw.hpp"
#include "core/io/Hdf5.hpp"
#include "core/io/JsonInclude.hpp"
#include "core/study/BaseScene.hpp"
#include "core/analysis/PlotScript.hpp"
#include "core/study/Sweep.hpp"

namespace gp {

namespace fs = std::filesystem;

namespace {

// A "set" object (the file's fixed changes, or one target's): JSON pointers into the base scene and
// their values, each pointer checked against the base when it was read. Errors go to d under
// `where`; the example pointer and value go into the messages.
std::vector<std::pair<std::string, json>> read_pointer_set(const json& set, const std::string& where, const json& base,
                                                            const std::string& base_file, const std::string& example,
                                                            const std::string& example_value, Diagnostics& d) {
  std::vector<std::pair<std::string, json>> out;
  if (!set.is_object() || set.empty()) {
    d.error(where, "found " + set.dump() + "; allowed: an object of JSON pointers into the base scene and their values, e.g. {\"" +
                       example + "\": " + example_value + "}");
    return out;
  }
  for (const auto& [ptr, v] : set.items()) {
    try {
      const json::json_pointer at(ptr);
      const std::string why = !base.is_object() ? "" : at.empty() ? "the whole scene" : pointer_problem(base, base_file, at);
      if (!why.empty()) d.error(where, "\"" + ptr + "\": " + why + "; allowed: a pointer to a value of the base scene");
      else out.push_back({ptr, v});
    } catch (const json::exception&) {
      d.error(where, "\"" + ptr + "\" is not a JSON pointer; allowed: e.g. \"" + example + "\"");
    }
  }
  return out;
}

std::string resolve(const std::string& rel, const std::string& relative_to) {
  const fs::path p(rel);
  return (p.is_absolute() ? p : fs::path(relative_to).parent_path() / p).lexically_normal().string();
}

std::string fmt(double v, int digits = 4) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace

CalibrationSpec read_calibration(const std::string& path) {
  Diagnostics d;
  d.file = path;
  CalibrationSpec s;
  s.file = path;
  json j = parse_json_document(path, "calibration file", s.text);
  JsonObject root(&j, "", &d);
  d.throw_if_any();
  const std::string base = root.string("base_scene");
  s.max_evaluations = int(root.integer("max_evaluations", 1, 100000, 60));
  s.x_tolerance = root.number("x_tolerance", 1e-8, 0.5, 1e-3, false);
  s.initial_step = root.number("initial_step", 1e-4, 0.5, 0.1, false);
  s.sensitivity_step = root.number("sensitivity_step", 1e-4, 0.25, 0.02, false);
  s.threads_per_run = int(root.integer("threads_per_run", 1, 1024, 1));
  if (root.has("window")) {
    const std::vector<double> w = root.numbers("window", 2);
    if (w.size() == 2) {
      s.window_lo = w[0];
      s.window_hi = w[1];
      if (!(w[0] >= 0 && w[0] < w[1] && w[1] <= 1))
        d.error("/window", "found [" + fmt(w[0]) + ", " + fmt(w[1]) + "]; allowed: [lo, hi] strains with 0 <= lo < hi <= 1");
    }
  }
  root.string("objective", {"rms_relative"}, "rms_relative");
  auto params = root.objects("parameters", true, 1);
  auto curves = root.objects("curves", false);
  auto targets = root.objects("targets", false);
  if (curves.empty() && targets.empty())
    d.error("/curves", "missing: a calibration needs measured \"curves\" (stress-strain), \"targets\" (summary values), or both");

  if (!base.empty()) {
    BaseScene b = read_base_scene(base, path, "calibration", d);
    s.base_file = b.file;
    s.base_text = std::move(b.text);
    s.base = std::move(b.value);
  }

  // Fixed changes to the base scene ("set": {pointer: value}), made before anything else reads it:
  // another contact law, the bond yields of a variant, without a copy of the scene file.
  if (j.contains("set")) {
    root.object("set");  // a known key; its own keys are JSON pointers, read here
    const auto changes = read_pointer_set(j["set"], "/set", s.base, s.base_file, "/contact_law/model", "\"hertz_mindlin_plastic\"", d);
    if (s.base.is_object() && !changes.empty()) {
      for (const auto& [ptr, v] : changes) s.base[json::json_pointer(ptr)] = v;
      s.base_text = s.base.dump(1);  // what the runs and the log's identity use
    }
  }

  for (std::size_t k = 0; k < params.size(); ++k) {
    JsonObject& p = params[k];
    CalibrationParameter c;
    if (p.has("path")) c.paths.push_back(p.string("path"));
    for (auto& str : p.string_array("paths", 1)) c.paths.push_back(str);
    if (c.paths.empty()) d.error(p.path(), "no \"path\" (a JSON pointer into the base scene) or \"paths\" (several)");
    c.name = p.string("name", {}, c.paths.empty() ? "parameter " + std::to_string(k) : c.paths.front());
    c.min = p.number("min", -JsonObject::kInf, JsonObject::kInf);
    c.max = p.number("max", -JsonObject::kInf, JsonObject::kInf);
    c.start = p.number("start", -JsonObject::kInf, JsonObject::kInf, 0.5 * (c.min + c.max));
    c.log_scale = p.string("scale", {"linear", "log"}, "linear") == "log";
    p.finish();
    if (!(c.min < c.max)) d.error(p.path(), "min " + fmt(c.min) + " is not below max " + fmt(c.max));
    else if (!(c.start >= c.min && c.start <= c.max))
      d.error(p.path() + "/start", "found " + fmt(c.start) + "; allowed: [" + fmt(c.min) + ", " + fmt(c.max) + "]");
    if (c.log_scale && !(c.min > 0)) d.error(p.path() + "/scale", "\"log\" needs min > 0; found min " + fmt(c.min));
    if (s.base.is_object())
      for (const auto& ptr : c.paths) {
        try {
          const std::string why = pointer_problem(s.base, s.base_file, json::json_pointer(ptr));
          if (!why.empty()) d.error(p.path(), "\"" + ptr + "\": " + why);
        } catch (const json::exception& e) {
          d.error(p.path(), "\"" + ptr + "\" is not a JSON pointer (" + e.what() + ")");
        }
      }
    s.parameters.push_back(c);
  }

  for (JsonObject& c : curves) {
    MeasuredCurve m;
    const std::string file = c.string("file");
    const std::string xs = c.string("strain_column", {}, "strain"), ys = c.string("stress_column", {}, "stress_Pa");
    m.has_moisture = c.has("moisture_percent");
    m.moisture_percent = c.number("moisture_percent", 0, 99, 0);
    m.weight = c.number("weight", 0, 1e6, 1, true);
    c.finish();
    if (file.empty()) continue;
    m.file = resolve(file, path);
    try {
      Points p = read_points(m.file, xs, ys);
      m.strain = p.x;
      m.stress_Pa = p.y;
      int in_window = 0;
      for (std::size_t k = 0; k < m.strain.size(); ++k) {
        if (m.stress_Pa[k] <= 0 && m.strain[k] >= s.window_lo && m.strain[k] <= s.window_hi)
          d.error(c.path() + "/file", m.file + ": stress " + fmt(m.stress_Pa[k]) + " Pa at strain " + fmt(m.strain[k]) +
                                          " in the window: a relative error needs stresses > 0 there");
        in_window += m.strain[k] >= s.window_lo && m.strain[k] <= s.window_hi;
      }
      if (in_window < 2)
        d.error(c.path() + "/file", m.file + ": " + std::to_string(in_window) + " points between strains " + fmt(s.window_lo) +
                                        " and " + fmt(s.window_hi) + "; allowed: at least 2");
    } catch (const std::invalid_argument& e) {
      d.error(c.path() + "/file", e.what());
    }
    if (m.has_moisture && s.base.is_object() && !s.base.contains("moisture"))
      d.error(c.path() + "/moisture_percent", "the base scene " + s.base_file + " has no /moisture to set");
    s.curves.push_back(m);
  }
  for (std::size_t t = 0; t < targets.size(); ++t) {
    JsonObject& c = targets[t];
    MeasuredPoint m;
    m.has_moisture = c.has("moisture_percent");
    m.moisture_percent = c.number("moisture_percent", 0, 99, 0);
    m.weight = c.number("weight", 0, 1e6, 1, true);
    c.object("summary", true);  // read below: its keys are the run's summary keys, any of them
    if (c.has("set")) c.object("set");  // read below: its keys are JSON pointers into the base scene
    c.finish();
    const json& values = j["targets"][t]["summary"];
    const std::string at = c.path() + "/summary";
    if (j["targets"][t].contains("set"))
      for (auto& [ptr, v] : read_pointer_set(j["targets"][t]["set"], c.path() + "/set", s.base, s.base_file,
                                             "/particles/granule_bed/seed", "2", d)) {
        if (ptr == "/moisture/value_percent")
          d.error(c.path() + "/set", "\"" + ptr + "\": give the target's moisture as \"moisture_percent\"");
        else m.set.push_back({ptr, v});
      }
    if (values.is_object() && values.empty())
      d.error(at, "found {}; allowed: measured values by summary key, e.g. {\"green_density_wet_after_unloading_kg_m3\": 1747}");
    if (values.is_object())
      for (const auto& [key, v] : values.items()) {
        if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() == 0) {
          d.error(at + "/" + key, "found " + v.dump() + "; allowed: a finite number other than 0 (errors are relative to it)");
          continue;
        }
        m.keys.push_back(key);
        m.values.push_back(v.get<double>());
      }
    if (m.has_moisture && s.base.is_object() && !s.base.contains("moisture"))
      d.error(c.path() + "/moisture_percent", "the base scene " + s.base_file + " has no /moisture to set");
    s.targets.push_back(m);
  }
  root.finish();
  d.throw_if_any();
  return s;
}

double target_objective(const std::map<std::string, double>& summary, const MeasuredPoint& m, double& weight_sum) {
  double sum = 0;
  for (std::size_t q = 0; q < m.keys.size(); ++q) {
    const auto it = summary.find(m.keys[q]);
    const double rel = it != summary.end() && std::isfinite(it->second) ? (it->second - m.values[q]) / m.values[q] : 1.0;
    sum += m.weight * rel * rel;
    weight_sum += m.weight;
  }
  return sum;
}

double curve_objective(const std::vector<double>& e, const std::vector<double>& s, const MeasuredCurve& m, double lo, double hi,
                       double& weight_sum) {
  double sum = 0;
  const double e_max = e.empty() ? -1 : e.back();
  for (std::size_t k = 0; k < m.strain.size(); ++k) {
    const double x = m.strain[k];
    if (x < lo || x > hi) continue;
    double rel = 1;  // not reached by the simulation: as bad as a zero stress
    if (e.size() >= 2 && x >= e.front() && x <= e_max) {
      const std::size_t j = std::size_t(std::upper_bound(e.begin(), e.end(), x) - e.begin());
      const std::size_t j1 = std::min(std::max<std::size_t>(j, 1), e.size() - 1);
      const double t = e[j1] > e[j1 - 1] ? (x - e[j1 - 1]) / (e[j1] - e[j1 - 1]) : 0;
      const double sim = s[j1 - 1] + t * (s[j1] - s[j1 - 1]);
      rel = (sim - m.stress_Pa[k]) / m.stress_Pa[k];
    }
    sum += m.weight * rel * rel;
    weight_sum += m.weight;
  }
  return sum;
}

namespace {

// One logged evaluation.
struct Evaluation {
  std::vector<double> x;      // the parameters (not scaled)
  double objective = 0;
  int status = 0;             // 0: every run succeeded; else the first failed run's exit code
  std::string message;
  double wall_s = 0;
  std::vector<std::vector<double>> strain, stress;  // per curve, the simulated loading branch
  std::vector<std::vector<double>> target_values;   // per target, the run's values of its keys (NaN: absent)
};

// Parameter scaling to the optimizer's unit box.
double to_unit(const CalibrationParameter& p, double x) {
  return p.log_scale ? std::log(x / p.min) / std::log(p.max / p.min) : (x - p.min) / (p.max - p.min);
}
double from_unit(const CalibrationParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  return p.log_scale ? p.min * std::exp(u * std::log(p.max / p.min)) : p.min + u * (p.max - p.min);
}

// The loading branch (phase 1) of a run's strain-stress series.
void loading_branch(const SweepOutcome& o, std::vector<double>& e, std::vector<double>& s) {
  int ce = -1, cs = -1, cp = -1;
  for (std::size_t c = 0; c < o.columns.size(); ++c) {
    if (o.columns[c] == "strain") ce = int(c);
    if (o.columns[c] == "stress_Pa") cs = int(c);
    if (o.columns[c] == "phase") cp = int(c);
  }
  if (ce < 0 || cs < 0) return;
  for (std::size_t k = 0; k < o.series[ce].size(); ++k) {
    if (cp >= 0 && o.series[cp][k] != 1) continue;
    if (!e.empty() && o.series[ce][k] <= e.back()) continue;  // strictly increasing for interpolation
    e.push_back(o.series[ce][k]);
    s.push_back(o.series[cs][k]);
  }
}

class Calibrator {
 public:
  Calibrator(const CalibrationSpec& s, const CalibrationOptions& o, std::ostream& out) : s_(s), o_(o), out_(out) {
    log_path_ = o.out_dir + "/calibration.h5";
  }
  // Under mpirun every rank runs the same optimizer (same points, same outcomes read from the
  // shared folder); rank 0 alone prints and writes.
  bool lead() const { return sweep_rank() == 0; }

  // Earlier evaluations of the same calibration (same file text and base scene), for resuming.
  void load_log() {
    if (!fs::exists(log_path_)) return;
    h5::Id f(H5Fopen(log_path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    if (!f.valid()) throw SceneError(log_path_ + ": exists but is not a readable HDF5 file: move it away or choose another --out\n");
    {
      if (h5::read_attr(f, "calibration_json") != s_.text || h5::read_attr(f, "base_scene_json") != s_.base_text)
        throw SceneError(log_path_ + ": was written by a different calibration file or base scene: choose another --out, or "
                                     "delete it to start again\n");
      if (h5::exists(f, "/evaluations/objective")) {
        const auto obj = h5::read_dataset(f, "/evaluations/objective");
        const auto par = h5::read_dataset(f, "/evaluations/parameters");
        const auto st = h5::read_dataset(f, "/evaluations/status");
        const auto wall = h5::read_dataset(f, "/evaluations/wall_s");
        const std::size_t P = s_.parameters.size();
        for (std::size_t k = 0; k < obj.size(); ++k) {
          Evaluation e;
          e.x.assign(par.begin() + long(k * P), par.begin() + long((k + 1) * P));
          e.objective = obj[k];
          e.status = int(st[k]);
          e.wall_s = wall[k];
          for (std::size_t c = 0; c < s_.curves.size(); ++c) {
            const std::string g = "/evaluations/" + std::to_string(k) + "/curve_" + std::to_string(c);
            e.strain.push_back(h5::exists(f, g + "/strain") ? h5::read_dataset(f, g + "/strain") : std::vector<double>{});
            e.stress.push_back(h5::exists(f, g + "/stress_Pa") ? h5::read_dataset(f, g + "/stress_Pa") : std::vector<double>{});
          }
          for (std::size_t t = 0; t < s_.targets.size(); ++t) {
            const std::string g = "/evaluations/" + std::to_string(k) + "/target_" + std::to_string(t) + "/values";
            e.target_values.push_back(h5::exists(f, g) ? h5::read_dataset(f, g) : std::vector<double>{});
          }
          log_.push_back(std::move(e));
        }
      }
    }
    f.reset();
    if (!log_.empty())
      out_ << "calibrate: resuming: " << log_.size() << " evaluations in " << log_path_ << " are reused, not rerun\n";
  }

  // Objective at x (scaled), from the log when this exact point was evaluated before.
  double objective(const std::vector<double>& u) {
    std::vector<double> x(u.size());
    for (std::size_t p = 0; p < u.size(); ++p) x[p] = from_unit(s_.parameters[p], u[p]);
    ++calls_;
    for (const Evaluation& e : log_)
      if (e.x == x) {
        note_best(x, e.objective);
        print(e, calls_, true);
        return e.objective;
      }
    std::vector<Evaluation> batch = evaluate({x});
    note_best(x, batch[0].objective);
    print(batch[0], calls_, false);
    return batch[0].objective;
  }

  // The best point the optimizer asked for (not the sensitivity runs).
  void note_best(const std::vector<double>& x, double objective) {
    if (objective < best_objective_) {
      best_objective_ = objective;
      best_x_ = x;
    }
  }
  const std::vector<double>& best_x() const { return best_x_; }
  double best_objective() const { return best_objective_; }

  // Runs the points (each with every curve) as one parallel sweep, logs them, returns them.
  std::vector<Evaluation> evaluate(const std::vector<std::vector<double>>& points) {
    const auto t0 = std::chrono::steady_clock::now();
    SweepSpec sw;
    sw.file = s_.file;
    sw.text = s_.text;
    sw.base_file = s_.base_file;
    sw.base_text = s_.base_text;
    sw.base = s_.base;
    sw.combine = "zip";
    sw.threads_per_run = s_.threads_per_run;
    for (const auto& p : s_.parameters)
      for (const auto& path : p.paths) sw.parameters.push_back({path, {}});
    // One run per curve, then one per target, for each point; each at its moisture when one sets it.
    std::vector<std::pair<bool, double>> moistures;
    for (const MeasuredCurve& c : s_.curves) moistures.push_back({c.has_moisture, c.moisture_percent});
    for (const MeasuredPoint& t : s_.targets) moistures.push_back({t.has_moisture, t.moisture_percent});
    const bool moisture = std::any_of(moistures.begin(), moistures.end(), [](const auto& m) { return m.first; });
    if (moisture) sw.parameters.push_back({"/moisture/value_percent", {}});
    // The pointers some target's "set" changes: one more column each; the other runs keep the base's value.
    std::vector<std::string> set_paths;
    for (const MeasuredPoint& t : s_.targets)
      for (const auto& [ptr, v] : t.set)
        if (std::find(set_paths.begin(), set_paths.end(), ptr) == set_paths.end()) set_paths.push_back(ptr);
    for (const std::string& ptr : set_paths) sw.parameters.push_back({ptr, {}});
    for (const auto& x : points)
      for (std::size_t c = 0; c < moistures.size(); ++c) {
        const auto& [has, percent] = moistures[c];
        std::vector<json> run;
        for (std::size_t p = 0; p < s_.parameters.size(); ++p)
          for (std::size_t q = 0; q < s_.parameters[p].paths.size(); ++q) run.push_back(x[p]);
        if (moisture) run.push_back(has ? percent : s_.base.value("/moisture/value_percent"_json_pointer, 0.0));
        for (const std::string& ptr : set_paths) {
          json v = s_.base.at(json::json_pointer(ptr));
          if (c >= s_.curves.size())
            for (const auto& [tp, tv] : s_.targets[c - s_.curves.size()].set)
              if (tp == ptr) v = tv;
          run.push_back(v);
        }
        sw.runs.push_back(run);
      }
    for (std::size_t q = 0; q < sw.parameters.size(); ++q)
      for (const auto& r : sw.runs) sw.parameters[q].values.push_back(r[q]);
    const std::string dir = o_.out_dir + "/evaluation_" + std::to_string(log_.size());
    out_ << std::flush;  // the workers are forked: nothing buffered may be printed twice
    SweepOptions so;
    so.out_dir = dir;
    so.processes = o_.processes;
    std::ofstream sweep_log(o_.out_dir + "/sweeps.log", std::ios::app);
    run_sweep(sw, so, sweep_log);

    std::vector<Evaluation> result;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t i = 0; i < points.size(); ++i) {
      Evaluation e;
      e.x = points[i];
      e.wall_s = wall / points.size();
      double sum = 0, weights = 0;
      const std::size_t per_point = s_.curves.size() + s_.targets.size();
      for (std::size_t c = 0; c < per_point; ++c) {
        const std::size_t k = i * per_point + c;
        bool ok = false;
        const std::string text = read_text_file(dir + "/run_" + std::to_string(k) + "/outcome.json", ok);
        SweepOutcome o;
        if (ok) {
          try {
            o = outcome_from_json(text);
          } catch (const std::exception& ex) {
            o.exit_code = 1;
            o.message = ex.what();
          }
        } else {
          o.message = "no outcome written";
        }
        const bool is_curve = c < s_.curves.size();
        const std::string item = is_curve ? "curve " + std::to_string(c) : "target " + std::to_string(c - s_.curves.size());
        if (o.exit_code != 0 && e.status == 0) {
          e.status = o.exit_code;
          e.message = item + ": " + o.message;
        }
        if (is_curve) {
          std::vector<double> es, ss;
          if (o.exit_code == 0) loading_branch(o, es, ss);
          sum += curve_objective(es, ss, s_.curves[c], s_.window_lo, s_.window_hi, weights);
          e.strain.push_back(es);
          e.stress.push_back(ss);
          continue;
        }
        const MeasuredPoint& t = s_.targets[c - s_.curves.size()];
        std::vector<double> values;
        for (const std::string& key : t.keys) {
          const auto it = o.summary.find(key);
          if (it != o.summary.end()) values.push_back(it->second);
          else {
            values.push_back(std::nan(""));
            // A key that a finished run does not print is a typo, not a miss: stop before hours are spent.
            if (o.exit_code == 0) {
              std::string known;
              for (const auto& [k2, v2] : o.summary) known += (known.empty() ? "" : ", ") + k2;
              bad_input_ = s_.file + ": /targets/" + std::to_string(c - s_.curves.size()) + "/summary/" + key +
                           ": the run's summary has no such key; allowed: " + known + "\n";
              throw nlopt::forced_stop();  // NLopt keeps no message: run_calibration reports bad_input()
            }
          }
        }
        const std::map<std::string, double> summary = o.exit_code == 0 ? o.summary : std::map<std::string, double>{};
        sum += target_objective(summary, t, weights);
        e.target_values.push_back(values);
      }
      e.objective = weights > 0 ? std::sqrt(sum / weights) : 1;
      log_.push_back(e);
      result.push_back(e);
    }
    sweep_barrier();  // every rank has read the outcomes
    if (lead()) {
      std::error_code ec;
      fs::remove_all(dir, ec);  // the log holds what the objective needs; the runs' files would fill the disk
      write_log();
    }
    return result;
  }

  void print(const Evaluation& e, int n, bool reused) {
    out_ << "[calibrate] evaluation " << n << ":";
    for (std::size_t p = 0; p < e.x.size(); ++p) out_ << " " << s_.parameters[p].name << " = " << fmt(e.x[p], 6);
    out_ << "  objective " << fmt(e.objective, 5) << " (best " << fmt(best_objective_, 5) << ")";
    if (reused) out_ << "  [from the log]";
    else out_ << "  wall " << fmt(e.wall_s, 3) << " s";
    if (e.status != 0) out_ << "  a run failed (exit " << e.status << "): " << e.message.substr(0, e.message.find('\n'));
    out_ << "\n" << std::flush;
  }

  // The whole log, rewritten atomically (write, then rename): a kill never leaves it half-written.
  void write_log() const {
    const std::string tmp = log_path_ + ".tmp";
    h5::Id f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    if (!f.valid()) throw std::runtime_error("HDF5: cannot create " + tmp);
    {
      h5::write_attr(f, "calibration_json", s_.text);
      h5::write_attr(f, "calibration_file", s_.file);
      h5::write_attr(f, "base_scene_json", s_.base_text);
      h5::write_attr(f, "base_scene_file", s_.base_file);
      h5::write_attr(f, "granupress_version", std::string(kVersion));
      h5::write_attr(f, "git_commit", std::string(kGitCommit));
      std::string names;
      for (const auto& p : s_.parameters) names += (names.empty() ? "" : "\n") + p.name;
      h5::write_attr(f, "parameter_names", names);
      const h5::Id g(H5Gcreate2(f, "evaluations", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
      const std::size_t n = log_.size(), P = s_.parameters.size();
      std::vector<double> par, obj, st, wall;
      for (const auto& e : log_) {
        par.insert(par.end(), e.x.begin(), e.x.end());
        obj.push_back(e.objective);
        st.push_back(e.status);
        wall.push_back(e.wall_s);
      }
      h5::write_dataset(g, "parameters", par.data(), n, P);
      h5::write_dataset(g, "objective", obj.data(), n);
      h5::write_dataset(g, "status", st.data(), n);
      h5::write_dataset(g, "wall_s", wall.data(), n);
      for (std::size_t k = 0; k < n; ++k) {
        const h5::Id ek(H5Gcreate2(g, std::to_string(k).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
        h5::write_attr(ek, "objective", log_[k].objective);
        h5::write_attr(ek, "message", log_[k].message);
        for (std::size_t c = 0; c < log_[k].strain.size(); ++c) {
          const h5::Id ck(H5Gcreate2(ek, ("curve_" + std::to_string(c)).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
          h5::write_dataset(ck, "strain", log_[k].strain[c].data(), log_[k].strain[c].size());
          h5::write_dataset(ck, "stress_Pa", log_[k].stress[c].data(), log_[k].stress[c].size());
        }
        for (std::size_t t = 0; t < log_[k].target_values.size(); ++t) {
          const h5::Id tk(H5Gcreate2(ek, ("target_" + std::to_string(t)).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
          h5::write_dataset(tk, "values", log_[k].target_values[t].data(), log_[k].target_values[t].size());
        }
      }
    }
    f.close_checked("closing the calibration log");
    fs::rename(tmp, log_path_);
  }

  const std::vector<Evaluation>& log() const { return log_; }
  const std::string& bad_input() const { return bad_input_; }
  int calls() const { return calls_; }

 private:
  const CalibrationSpec& s_;
  const CalibrationOptions& o_;
  std::ostream& out_;
  std::string log_path_;
  std::vector<Evaluation> log_;
  int calls_ = 0;
  double best_objective_ = HUGE_VAL;
  std::vector<double> best_x_;
  std::string bad_input_;  // found only once a run has printed its summary
};

double nlopt_objective(const std::vector<double>& u, std::vector<double>& grad, void* data) {
  (void)grad;  // derivative-free
  return static_cast<Calibrator*>(data)->objective(u);
}

}  // namespace

int run_calibration(const CalibrationSpec& s, const CalibrationOptions& o, std::ostream& all_out) {
  if (sweep_ranks() > 0 && o.processes > 0)
    throw SceneError("--processes does not go with mpirun: under mpirun each evaluation's runs are spread over the " +
                     std::to_string(sweep_ranks()) + " MPI ranks\n");
  fs::create_directories(o.out_dir);
  std::ostringstream elsewhere;  // what ranks other than 0 would print
  std::ostream& out = sweep_rank() == 0 ? all_out : elsewhere;
  Calibrator cal(s, o, out);
  cal.load_log();
  const std::size_t P = s.parameters.size();
  const int max_eval = o.max_evaluations > 0 ? o.max_evaluations : s.max_evaluations;
  out << "calibrate: " << P << " parameter" << (P > 1 ? "s" : "") << ", " << s.curves.size() << " measured curve"
      << (s.curves.size() != 1 ? "s" : "") << ", " << s.targets.size() << " measured summary point"
      << (s.targets.size() != 1 ? "s" : "") << ", strain window " << fmt(s.window_lo) << "-" << fmt(s.window_hi)
      << ", objective: RMS of the relative errors (stresses and summary values); " << (P >= 2 ? "BOBYQA" : "COBYLA (BOBYQA needs 2 or more parameters)")
      << " (NLopt), at most " << max_eval << " evaluations; log " << o.out_dir << "/calibration.h5\n";

  // BOBYQA builds a quadratic model from 2n+1 points and needs n >= 2; one parameter uses COBYLA.
  nlopt::opt opt(P >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA, unsigned(P));
  opt.set_lower_bounds(std::vector<double>(P, 0.0));
  opt.set_upper_bounds(std::vector<double>(P, 1.0));
  opt.set_min_objective(nlopt_objective, &cal);
  opt.set_xtol_abs(s.x_tolerance);
  opt.set_maxeval(max_eval);
  opt.set_initial_step(s.initial_step);
  std::vector<double> u(P);
  for (std::size_t p = 0; p < P; ++p) u[p] = to_unit(s.parameters[p], s.parameters[p].start);
  double best = 0;
  nlopt::result result;
  try {
    result = opt.optimize(u, best);
  } catch (const nlopt::roundoff_limited&) {
    result = nlopt::ROUNDOFF_LIMITED;
  } catch (const std::exception& e) {
    if (!cal.bad_input().empty()) throw SceneError(cal.bad_input());
    out << "calibrate: the optimizer stopped: " << e.what() << " (the log keeps every evaluation; run again to resume)\n";
    return 1;
  }
  const bool finished = result != nlopt::MAXEVAL_REACHED;
  const std::vector<double> xbest = cal.best_x();
  best = cal.best_objective();
  for (std::size_t p = 0; p < P; ++p) u[p] = to_unit(s.parameters[p], xbest[p]);
  out << "calibrate: " << (finished ? "converged" : "stopped at the evaluation limit") << " after " << cal.calls()
      << " evaluations (NLopt result " << int(result) << "); best objective " << fmt(best, 5) << "\n";

  // Sensitivity: central differences in the scaled parameters, all points run as one parallel batch.
  std::vector<std::vector<double>> pts;
  for (std::size_t p = 0; p < P; ++p) {
    for (double sign : {-1.0, 1.0}) {
      std::vector<double> x = xbest;
      x[p] = from_unit(s.parameters[p], u[p] + sign * s.sensitivity_step);
      pts.push_back(x);
    }
  }
  std::vector<Evaluation> sens;
  if (finished) {
    out << "calibrate: sensitivity: " << pts.size() << " runs around the optimum (±" << s.sensitivity_step
        << " of each parameter's scaled range)\n";
    sens = cal.evaluate(pts);
  }

  json j = {{"kind", "calibration"},
            {"calibration_file", s.file},
            {"base_scene_file", s.base_file},
            {"converged", finished},
            {"evaluations", cal.calls()},
            {"best_objective", best},
            {"window", {s.window_lo, s.window_hi}},
            {"granupress_version", kVersion},
            {"git_commit", kGitCommit}};
  const Evaluation* be = nullptr;
  for (const auto& e : cal.log())
    if (e.x == xbest) be = &e;
  out << "\n| parameter | best | min | max | sensitivity x d(objective)/dx |\n|---|---|---|---|---|\n";
  for (std::size_t p = 0; p < P; ++p) {
    json pj = {{"name", s.parameters[p].name}, {"paths", s.parameters[p].paths}, {"best", xbest[p]},
               {"min", s.parameters[p].min},   {"max", s.parameters[p].max},     {"start", s.parameters[p].start}};
    std::string sens_text = "-";
    if (!sens.empty()) {
      const Evaluation &lo = sens[2 * p], &hi = sens[2 * p + 1];
      // Central difference; x d(objective)/dx is the change of the objective per relative change of x.
      const double dodx = (hi.objective - lo.objective) / (hi.x[p] - lo.x[p]);
      const double d = xbest[p] * dodx;
      pj["sensitivity"] = {{"objective_minus", lo.objective}, {"objective_plus", hi.objective}, {"x_minus", lo.x[p]},
                           {"x_plus", hi.x[p]},             {"d_objective_dx", dodx}, {"x_d_objective_dx", d}};
      sens_text = fmt(d, 3) + " (objective " + fmt(lo.objective, 4) + " at " + fmt(lo.x[p], 4) + ", " + fmt(hi.objective, 4) +
                  " at " + fmt(hi.x[p], 4) + ")";
    }
    j["parameters"].push_back(pj);
    out << "| " << s.parameters[p].name << " | " << fmt(xbest[p], 6) << " | " << fmt(s.parameters[p].min) << " | "
        << fmt(s.parameters[p].max) << " | " << sens_text << " |\n";
  }
  std::vector<double> hist;
  json hx = json::array();
  for (const auto& e : cal.log()) {
    hist.push_back(e.objective);
    hx.push_back(e.x);
  }
  j["history_objective"] = hist;
  j["history_parameters"] = hx;
  for (std::size_t k = 0; k < s.curves.size(); ++k) {
    json cj = {{"file", s.curves[k].file},
               {"moisture_percent", s.curves[k].has_moisture ? s.curves[k].moisture_percent
                                                             : s.base.value("/moisture/value_percent"_json_pointer, 0.0)},
               {"weight", s.curves[k].weight},
               {"measured_strain", s.curves[k].strain},
               {"measured_stress_Pa", s.curves[k].stress_Pa}};
    if (be) {
      cj["simulated_strain"] = be->strain[k];
      cj["simulated_stress_Pa"] = be->stress[k];
    }
    j["curves"].push_back(cj);
  }
  if (!j.contains("curves")) j["curves"] = json::array();  // the figure reads it
  for (std::size_t t = 0; t < s.targets.size(); ++t) {
    const MeasuredPoint& m = s.targets[t];
    json tj = {{"moisture_percent", m.has_moisture ? m.moisture_percent : s.base.value("/moisture/value_percent"_json_pointer, 0.0)},
               {"weight", m.weight}};
    for (std::size_t q = 0; q < m.keys.size(); ++q) {
      tj["measured"][m.keys[q]] = m.values[q];
      if (be && t < be->target_values.size()) tj["simulated"][m.keys[q]] = be->target_values[t][q];
    }
    std::string set_text;
    for (const auto& [ptr, v] : m.set) {
      tj["set"][ptr] = v;
      set_text += ", " + ptr + " = " + v.dump();
    }
    j["targets"].push_back(tj);
    out << "target " << t << " (w = " << fmt(tj["moisture_percent"].get<double>()) << " %" << set_text << "):";
    for (std::size_t q = 0; q < m.keys.size(); ++q)
      out << " " << m.keys[q] << " measured " << fmt(m.values[q], 5) << ", best run "
          << (be && t < be->target_values.size() ? fmt(be->target_values[t][q], 5) : std::string("-")) << ";";
    out << "\n";
  }
  if (!cal.lead()) return finished ? 0 : 1;
  const std::string path = o.out_dir + "/calibration.json";
  write_text_file(path, j.dump(1) + "\n");
  out << "written " << path << " and " << o.out_dir << "/calibration.h5\n";
  if (o.plot && run_plot_script(path, o.out_dir) != 0) out << "note: the figure was not drawn (see the plot script's message)\n";
  return finished ? 0 : 1;
}

}  // namespace gp
