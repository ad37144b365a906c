#include "core/study/Sweep.hpp"

#include <hdf5.h>
#include <omp.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#ifdef GRANUPRESS_HAVE_MPI
#include <mpi.h>
#endif

#include "Version.hpp"
#include "core/io/Hdf5.hpp"
#include "core/io/JsonInclude.hpp"
#include "core/study/BaseScene.hpp"
#include "core/run/SceneRunner.hpp"
#include "core/run/SceneSpec.hpp"
#include "scenes/SceneTypes.hpp"

namespace gp {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxRuns = 100000;
const char* const kValuesAllowed = "a non-empty array of values (numbers, strings or any JSON)";

std::string shown(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  if (v.is_number()) return "a number " + s;
  if (v.is_string()) return "a string " + s;
  if (v.is_boolean()) return "a boolean " + s;
  if (v.is_array()) return "an array " + s;
  if (v.is_object()) return "an object " + s;
  return "null";
}

}  // namespace

// Where a pointer leaves the base scene: "" when it may be written there (an existing value, or a
// new last key of an existing object), else what is missing.
std::string pointer_problem(const json& base, const std::string& base_file, const json::json_pointer& ptr) {
  std::vector<json::json_pointer> chain;  // the pointer's prefixes, shortest first
  for (json::json_pointer p = ptr; !p.empty(); p = p.parent_pointer()) chain.push_back(p);
  std::reverse(chain.begin(), chain.end());
  const json* parent = &base;
  std::string parent_path = "/";
  for (std::size_t i = 0; i < chain.size(); ++i) {
    bool present = false;
    try {
      present = base.contains(chain[i]);
    } catch (const json::exception&) {
    }
    if (present) {
      parent = &base.at(chain[i]);
      parent_path = chain[i].to_string();
      continue;
    }
    const bool last = i + 1 == chain.size();
    if (last && parent->is_object()) return "";
    std::string why = chain[i].to_string() + " is not in the base scene " + base_file;
    if (!last && parent->is_object())
      why += " (only the last key of a pointer may be new: give the base scene \"" + chain[i].back() + "\": {...}, or sweep " +
             chain[i].to_string() + " itself with objects as values)";
    else if (parent->is_array()) why += " (" + parent_path + " has " + std::to_string(parent->size()) + " entries)";
    else if (!parent->is_object()) why += " (" + parent_path + " is " + shown(*parent) + ", not an object or array)";
    return why;
  }
  return "";
}

namespace {

std::string value_text(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string run_parameters_text(const SweepSpec& s, std::size_t k) {
  std::string t;
  for (std::size_t p = 0; p < s.parameters.size(); ++p)
    t += (p ? ", " : "") + s.parameters[p].path + " = " + s.runs[k][p].dump();
  return t;
}

// Doubles as JSON, bit for bit: finite ones as numbers (shortest text that reads back exactly),
// the others as strings.
json number_json(double x) {
  if (std::isfinite(x)) return x;
  if (std::isnan(x)) return "nan";
  return x > 0 ? "inf" : "-inf";
}

double json_number(const json& v) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s == "nan") return std::nan("");
    if (s == "inf") return HUGE_VAL;
    if (s == "-inf") return -HUGE_VAL;
  }
  throw std::runtime_error("outcome: found " + shown(v) + ", expected a number");
}

std::string number_text(double x) { return number_json(x).is_string() ? number_json(x).get<std::string>() : json(x).dump(); }

std::string first_line(const std::string& s) {
  const std::size_t e = s.find('\n');
  return e == std::string::npos ? s : s.substr(0, e);
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string h5_name(const std::string& column) { return h5::escaped_name(column); }

// Fixed-length strings (null padded), one per entry: a 1-D dataset or an attribute.
void write_strings(hid_t loc, const std::string& name, const std::vector<std::string>& v, bool attribute) {
  std::size_t len = 1;
  for (const auto& s : v) len = std::max(len, s.size());
  std::vector<char> buf(len * v.size(), '\0');
  for (std::size_t i = 0; i < v.size(); ++i) std::memcpy(buf.data() + i * len, v[i].data(), v[i].size());
  const h5::Id type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type, len);
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  const hsize_t n = v.size();
  const h5::Id space(H5Screate_simple(1, &n, nullptr));
  herr_t e;
  if (attribute) {
    const h5::Id a(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT));
    if (!a.valid()) throw std::runtime_error("HDF5: cannot create attribute " + name);
    e = H5Awrite(a, type, buf.data());
  } else {
    const h5::Id d(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!d.valid()) throw std::runtime_error("HDF5: cannot create dataset " + name);
    e = n ? H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) : 0;
  }
  h5::check(e, "string write");
}

// A group with default property lists (as sweep.h5 always had; not h5::create_group's untimed one).
h5::Id make_group(hid_t loc, const std::string& name) {
  h5::Id g(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!g.valid()) throw std::runtime_error("HDF5: cannot create group " + name);
  return g;
}

std::string run_dir(const std::string& dir, std::size_t k) { return dir + "/run_" + std::to_string(k); }

// Writes via a temporary file and a rename, so a reader never sees half an outcome.
bool write_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!(f << text) || !f.flush()) return false;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  return !ec;
}

// One run in this process: outcome file, progress line; returns the outcome's JSON text.
std::string run_and_record(const SweepSpec& s, std::size_t k, const std::string& dir, std::ostream& out) {
  SweepOutcome o = run_sweep_member(s, k, run_dir(dir, k));
  std::string text = outcome_to_json(o);
  const std::string file = run_dir(dir, k) + "/outcome.json";
  std::ostringstream line;
  if (!write_file(file, text)) line << "[sweep] error: cannot write " << file << "\n";
  line << "[sweep] run " << k + 1 << "/" << s.runs.size() << " (run_" << k << ")  " << run_parameters_text(s, k)
       << "  wall " << std::fixed << std::setprecision(2) << o.wall_s << " s  exit code " << o.exit_code;
  if (o.exit_code != 0) line << ": " << first_line(o.message);
  line << "\n";
  out << line.str() << std::flush;
  return text;
}

int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? int(n) : 1;
}

// The number of MPI ranks the launcher started (0: not started by mpirun), and this copy's rank.
int launcher_env(const char* const* names) {
  for (const char* const* n = names; *n; ++n)
    if (const char* v = std::getenv(*n)) {
      const int x = std::atoi(v);
      if (x >= 0) return x;
    }
  return -1;
}
int mpi_world_size() {
  static const char* const names[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MV2_COMM_WORLD_SIZE", nullptr};
  return std::max(0, launcher_env(names));
}
int mpi_env_rank() {
  static const char* const names[] = {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "MV2_COMM_WORLD_RANK", nullptr};
  return std::max(0, launcher_env(names));
}

void prepare_dirs(const SweepSpec& s, const std::string& dir, std::size_t first, std::size_t stride) {
  for (std::size_t k = first; k < s.runs.size(); k += stride) {
    fs::create_directories(run_dir(dir, k));
    std::error_code ec;
    fs::remove(run_dir(dir, k) + "/outcome.json", ec);  // nothing stale from an earlier sweep
  }
}

void print_header(const SweepSpec& s, const std::string& dir, const std::string& how, std::ostream& out) {
  out << "sweep: " << s.runs.size() << " runs of " << s.base_file << " (" << s.combine << " of";
  for (const auto& p : s.parameters) out << " " << p.path << " [" << p.values.size() << " values]";
  out << "), " << how << ", " << s.threads_per_run << " OpenMP thread" << (s.threads_per_run > 1 ? "s" : "")
      << " per run; output in " << dir << "\n"
      << std::flush;
}

// Rank 0 / the parent: the table and files, the closing lines, the exit code.
int finish(const SweepSpec& s, const std::vector<SweepOutcome>& outcomes, const std::string& dir, double wall,
           std::ostream& out) {
  int failed = 0;
  for (const auto& o : outcomes) failed += o.exit_code != 0;
  try {
    write_sweep_outputs(s, outcomes, dir);
  } catch (const std::exception& e) {
    std::cerr << "error: writing the sweep's table: " << e.what() << "\n";
    return 1;
  }
  char w[32];
  std::snprintf(w, sizeof w, "%.1f", wall);
  out << "sweep: " << outcomes.size() << " runs, " << (failed ? std::to_string(failed) + " failed" : "all succeeded")
      << " (wall " << w << " s)\n";
  for (const auto& o : outcomes)
    if (o.exit_code != 0)
      out << "  run " << o.run << " (" << run_parameters_text(s, o.run) << "): exit code " << o.exit_code << ": "
          << first_line(o.message) << "\n";
  out << "  results: " << dir << "/sweep.csv, " << dir << "/sweep.h5, " << dir << "/run_<k>/\n" << std::flush;
  return failed ? 1 : 0;
}

SweepOutcome parse_or_fail(const std::string& text, std::size_t k, const std::string& why_missing) {
  if (text.empty()) {
    SweepOutcome o;
    o.run = k;
    o.exit_code = 1;
    o.message = why_missing;
    return o;
  }
  try {
    SweepOutcome o = outcome_from_json(text);
    if (o.run != k) throw std::runtime_error("it is the outcome of run " + std::to_string(o.run));
    return o;
  } catch (const std::exception& e) {
    SweepOutcome o;
    o.run = k;
    o.exit_code = 1;
    o.message = std::string("unreadable outcome: ") + e.what();
    return o;
  }
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run_forked(const SweepSpec& s, const SweepOptions& opt, std::ostream& out) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = s.runs.size();
  const std::string& dir = opt.out_dir;
  int P = opt.processes > 0 ? opt.processes : std::max(1, available_cores() / s.threads_per_run);
  P = int(std::min<std::size_t>(std::size_t(P), n));
  fs::create_directories(dir);
  prepare_dirs(s, dir, 0, 1);
  print_header(s, dir, std::to_string(P) + " worker process" + (P > 1 ? "es" : ""), out);

  std::vector<std::string> missing(n, "no outcome written");
  if (P == 1) {
    omp_set_num_threads(s.threads_per_run);
    for (std::size_t k = 0; k < n && !stop_signal_received(); ++k) run_and_record(s, k, dir, out);
  } else {
    // fork() before this process enters any OpenMP region: the workers start their own thread pools.
    out.flush();
    std::fflush(nullptr);
    std::vector<pid_t> pids(std::size_t(P), -1);
    for (int w = 0; w < P; ++w) {
      const pid_t pid = fork();
      if (pid == 0) {
        int rc = 0;
        try {
          omp_set_num_threads(s.threads_per_run);
          // A stop signal (inherited handlers, install_stop_signals) checkpoints the run under way; no
          // further run starts.
          for (std::size_t k = std::size_t(w); k < n && !stop_signal_received(); k += std::size_t(P)) run_and_record(s, k, dir, out);
        } catch (...) {
          rc = 1;
        }
        out.flush();
        std::fflush(nullptr);
        _exit(rc);
      }
      if (pid < 0) {
        const std::string why = std::string("worker process not started: fork: ") + std::strerror(errno);
        for (std::size_t k = std::size_t(w); k < n; k += std::size_t(P)) missing[k] = why;
      }
      pids[std::size_t(w)] = pid;
    }
    for (int w = 0; w < P; ++w) {
      if (pids[std::size_t(w)] <= 0) continue;
      int status = 0;
      while (waitpid(pids[std::size_t(w)], &status, 0) < 0 && errno == EINTR) {
      }
      std::string why;
      if (WIFSIGNALED(status)) why = "worker process " + std::to_string(w) + " killed by signal " + std::to_string(WTERMSIG(status)) +
                                     " (" + strsignal(WTERMSIG(status)) + ") before writing this run's outcome";
      else if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
        why = "worker process " + std::to_string(w) + " exited with code " + std::to_string(WEXITSTATUS(status)) +
              " before writing this run's outcome";
      if (!why.empty())
        for (std::size_t k = std::size_t(w); k < n; k += std::size_t(P)) missing[k] = why;
    }
  }
  std::vector<SweepOutcome> outcomes;
  for (std::size_t k = 0; k < n; ++k) {
    bool ok = false;
    const std::string text = read_text_file(run_dir(dir, k) + "/outcome.json", ok);
    outcomes.push_back(parse_or_fail(ok ? text : "", k, missing[k]));
  }
  return finish(s, outcomes, dir, seconds_since(t0), out);
}

#ifdef GRANUPRESS_HAVE_MPI
// Waiting ranks sleep between polls instead of spinning in MPI, so that they leave the cores to
// the ranks still running.
void wait_politely(MPI_Request& req) {
  for (int done = 0;;) {
    MPI_Test(&req, &done, MPI_STATUS_IGNORE);
    if (done) return;
    usleep(2000);
  }
}

// MPI starts once per process and ends at exit, so a calibration can run many sweeps.
void ensure_mpi() {
  int started = 0;
  MPI_Initialized(&started);
  if (started) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);  // OpenMP threads, MPI from the main thread only
  std::atexit([] {
    int ended = 0;
    MPI_Finalized(&ended);
    if (!ended) MPI_Finalize();
  });
}

int run_mpi(const SweepSpec& s, const SweepOptions& opt, std::ostream& out) {
  const auto t0 = std::chrono::steady_clock::now();
  ensure_mpi();
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::size_t n = s.runs.size(), N = std::size_t(size), r = std::size_t(rank);
  const std::string& dir = opt.out_dir;
  int rc = 0;
  std::vector<std::string> mine;
  try {
    fs::create_directories(dir);
    prepare_dirs(s, dir, r, N);
    if (rank == 0) print_header(s, dir, std::to_string(size) + " MPI rank" + (size > 1 ? "s" : ""), out);
    omp_set_num_threads(s.threads_per_run);
    for (std::size_t k = r; k < n; k += N) mine.push_back(run_and_record(s, k, dir, out));
  } catch (const std::exception& e) {
    out << "[sweep] error on rank " << rank << ": " << e.what() << "\n" << std::flush;
  }
  // The outcomes travel as the same JSON text as outcome.json, so every way of running a sweep
  // gathers exactly the same numbers. One tag: each rank sends in run order, rank 0 receives in
  // run order, and messages between two ranks do not overtake each other.
  const int tag = 7, rc_tag = 8;
  if (rank != 0) {
    for (std::size_t k = r, i = 0; k < n; k += N, ++i) {
      const std::string text = i < mine.size() ? mine[i] : std::string();
      MPI_Request req;
      MPI_Isend(text.data(), int(text.size()), MPI_CHAR, 0, tag, MPI_COMM_WORLD, &req);
      wait_politely(req);
    }
    MPI_Request req;
    MPI_Irecv(&rc, 1, MPI_INT, 0, rc_tag, MPI_COMM_WORLD, &req);
    wait_politely(req);
  } else {
    std::vector<SweepOutcome> outcomes;
    for (std::size_t k = 0; k < n; ++k) {
      const int owner = int(k % N);
      std::string text;
      if (owner == 0) {
        if (k / N < mine.size()) text = mine[k / N];
      } else {
        MPI_Status st;
        for (int arrived = 0; !arrived;) {
          MPI_Iprobe(owner, tag, MPI_COMM_WORLD, &arrived, &st);
          if (!arrived) usleep(2000);
        }
        int count = 0;
        MPI_Get_count(&st, MPI_CHAR, &count);
        text.assign(std::size_t(count), '\0');
        MPI_Recv(text.data(), count, MPI_CHAR, owner, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      }
      outcomes.push_back(parse_or_fail(text, k, "rank " + std::to_string(owner) + " gave no outcome for this run"));
    }
    rc = finish(s, outcomes, dir, seconds_since(t0), out);
    for (int q = 1; q < size; ++q) MPI_Send(&rc, 1, MPI_INT, q, rc_tag, MPI_COMM_WORLD);  // every rank exits with it
  }
  return rc;
}
#endif

}  // namespace

SweepSpec read_sweep(const std::string& path) {
  Diagnostics d;
  d.file = path;
  SweepSpec s;
  s.file = path;
  json j = parse_json_document(path, "sweep file", s.text);
  JsonObject root(&j, "", &d);
  d.throw_if_any();
  const std::string base = root.string("base_scene");
  s.combine = root.string("combine", {"product", "zip"}, "product");
  s.threads_per_run = int(root.integer("threads_per_run", 1, 1024, 1));
  root.objects("parameters", true, 1);  // the array and its entries' types; the entries are read below
  root.finish();

  // The base scene, relative to the sweep file.
  bool have_base = false;
  if (!base.empty()) {
    BaseScene b = read_base_scene(base, path, "sweep", d);
    s.base_file = b.file;
    s.base_text = std::move(b.text);
    s.base = std::move(b.value);
    have_base = b.read && s.base.is_object();
    if (b.read && !have_base)
      d.error("/base_scene", "found \"" + base + "\": " + s.base_file + " holds " + shown(s.base) + "; allowed: a scene file (a JSON object)");
  }

  // The parameters: "values" may hold any JSON, so it is read here and the rest by a JsonObject.
  if (j.contains("parameters") && j["parameters"].is_array()) {
    const json& arr = j["parameters"];
    for (std::size_t i = 0; i < arr.size(); ++i) {
      if (!arr[i].is_object()) continue;  // reported above
      const std::string at = "/parameters/" + std::to_string(i);
      json rest = arr[i];
      rest.erase("values");
      JsonObject po(&rest, at, &d);
      SweepParameter p;
      p.path = po.string("path");
      po.object("values");  // absent from `rest`: only makes "values" a known key for finish()
      po.finish();
      const auto v = arr[i].find("values");
      if (v == arr[i].end()) d.error(at + "/values", std::string("missing required key; allowed: ") + kValuesAllowed);
      else if (!v->is_array() || v->empty()) d.error(at + "/values", "found " + shown(*v) + ", allowed: " + kValuesAllowed);
      else p.values = v->get<std::vector<json>>();
      if (!p.path.empty()) {
        for (const auto& q : s.parameters)
          if (q.path == p.path) d.error(at + "/path", "found \"" + p.path + "\", which an earlier parameter already sets; allowed: each path once");
        try {
          const json::json_pointer ptr(p.path);
          if (ptr.empty()) d.error(at + "/path", "found \"\" (the whole scene); allowed: a pointer to a value in the base scene");
          else if (have_base) {
            const std::string why = pointer_problem(s.base, s.base_file, ptr);
            if (!why.empty())
              d.error(at + "/path", "found \"" + p.path + "\": " + why +
                                        "; allowed: a JSON pointer to a value of the base scene, or to a new key of one of its objects");
          }
        } catch (const json::exception&) {
          d.error(at + "/path", "found \"" + p.path + "\", which is not a JSON pointer; allowed: a JSON pointer such as "
                                "\"/interactions/0/sliding_friction\" (it begins with '/'; '~' only as ~0 for '~' and ~1 for '/')");
        }
      }
      s.parameters.push_back(std::move(p));
    }
  }
  d.throw_if_any();

  // The runs.
  std::size_t n = 1;
  if (s.combine == "zip") {
    n = s.parameters[0].values.size();
    for (std::size_t i = 1; i < s.parameters.size(); ++i)
      if (s.parameters[i].values.size() != n)
        d.error("/parameters/" + std::to_string(i) + "/values",
                "found " + std::to_string(s.parameters[i].values.size()) + " values, allowed: " + std::to_string(n) +
                    " values, as many as /parameters/0/values (\"combine\": \"zip\" pairs the lists entry by entry)");
  } else {
    for (const auto& p : s.parameters) {
      n *= p.values.size();
      if (n > kMaxRuns) break;
    }
  }
  if (n > kMaxRuns)
    d.error("/parameters", "found more than " + std::to_string(kMaxRuns) + " runs (" + s.combine + "), allowed: at most " +
                               std::to_string(kMaxRuns));
  d.throw_if_any();
  s.runs.assign(n, std::vector<json>(s.parameters.size()));
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t rem = k;
    for (std::size_t p = s.parameters.size(); p-- > 0;) {
      const auto& v = s.parameters[p].values;
      if (s.combine == "zip") s.runs[k][p] = v[k];
      else {
        s.runs[k][p] = v[rem % v.size()];
        rem /= v.size();
      }
    }
  }

  // Each run's scene is validated now, so that nothing runs when one is bad. A problem shared by
  // several runs is listed once, with the runs that have it.
  std::vector<std::string> lines;
  std::map<std::string, std::vector<std::size_t>> runs_of;
  for (std::size_t k = 0; k < n; ++k) {
    try {
      read_scene_text(scene_of_run(s, k).dump(2), s.base_file);
    } catch (const SceneError& e) {
      std::istringstream msg(e.what());
      for (std::string line; std::getline(msg, line);) {
        if (line.empty()) continue;
        if (!runs_of.count(line)) lines.push_back(line);
        runs_of[line].push_back(k);
      }
    }
  }
  for (const auto& line : lines) {
    const auto& ks = runs_of[line];
    std::string which;
    if (ks.size() == n && n > 1) which = "in every run of the sweep " + path;
    else if (ks.size() == 1) which = "in run " + std::to_string(ks[0]) + " of the sweep " + path + ": " + run_parameters_text(s, ks[0]);
    else {
      which = "in runs";
      for (std::size_t i = 0; i < ks.size(); ++i) which += (i ? ", " : " ") + std::to_string(ks[i]);
      which += " of the sweep " + path;
    }
    d.errors.push_back(line + " (" + which + ")");
  }
  d.throw_if_any();
  return s;
}

json scene_of_run(const SweepSpec& s, std::size_t k) {
  json j = s.base;
  for (std::size_t p = 0; p < s.parameters.size(); ++p) j[json::json_pointer(s.parameters[p].path)] = s.runs[k][p];
  return j;
}

SweepOutcome run_sweep_member(const SweepSpec& s, std::size_t k, const std::string& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepOutcome o;
  o.run = k;
  std::ofstream log;
  try {
    fs::create_directories(out_dir);
    log.open(out_dir + "/log.txt");
    if (!log) throw std::runtime_error("cannot write " + out_dir + "/log.txt");
    log << "sweep " << s.file << ", run " << k << " of " << s.runs.size() << ": " << run_parameters_text(s, k) << "\n";
    const SceneSpec spec = read_scene_text(scene_of_run(s, k).dump(2), s.base_file);
    BuiltScene b = build_scene(spec, make_scene_controller(spec));
    describe(spec, b, log, estimated_cost(omp_get_max_threads()));
    RunOptions opt;
    opt.out_dir = out_dir;
    opt.quiet = true;
    RunOutcome r = run_scene(spec, b, opt, log);
    o.exit_code = r.exit_code;
    o.message = r.diagnosis;
    o.summary = std::move(r.summary);
    o.columns = std::move(r.columns);
    o.series.assign(o.columns.size(), {});
    for (const auto& row : r.rows)
      for (std::size_t c = 0; c < o.columns.size(); ++c) o.series[c].push_back(c < row.size() ? row[c] : std::nan(""));
  } catch (const SceneError& e) {
    o.exit_code = 2;
    o.message = e.what();
    while (!o.message.empty() && o.message.back() == '\n') o.message.pop_back();
    log << "error: invalid input\n" << e.what();
  } catch (const std::exception& e) {
    o.exit_code = 1;
    o.message = e.what();
    log << "error: " << e.what() << "\n";
  }
  o.wall_s = seconds_since(t0);
  return o;
}

std::string outcome_to_json(const SweepOutcome& o) {
  json j;
  j["run"] = o.run;
  j["exit_code"] = o.exit_code;
  j["message"] = o.message;
  j["wall_s"] = number_json(o.wall_s);
  j["summary"] = json::object();
  for (const auto& [key, v] : o.summary) j["summary"][key] = number_json(v);
  j["columns"] = o.columns;
  j["series"] = json::array();
  for (const auto& col : o.series) {
    json a = json::array();
    for (double x : col) a.push_back(number_json(x));
    j["series"].push_back(std::move(a));
  }
  return j.dump() + "\n";
}

SweepOutcome outcome_from_json(const std::string& text) {
  const json j = json::parse(text);
  SweepOutcome o;
  o.run = j.at("run").get<std::size_t>();
  o.exit_code = j.at("exit_code").get<int>();
  o.message = j.at("message").get<std::string>();
  o.wall_s = json_number(j.at("wall_s"));
  for (const auto& [key, v] : j.at("summary").items()) o.summary[key] = json_number(v);
  o.columns = j.at("columns").get<std::vector<std::string>>();
  for (const auto& col : j.at("series")) {
    std::vector<double> c;
    for (const auto& x : col) c.push_back(json_number(x));
    o.series.push_back(std::move(c));
  }
  if (o.series.size() != o.columns.size()) throw std::runtime_error("outcome: columns and series differ in number");
  return o;
}

void write_sweep_outputs(const SweepSpec& s, const std::vector<SweepOutcome>& outcomes, const std::string& dir) {
  fs::create_directories(dir);
  std::set<std::string> keys;
  for (const auto& o : outcomes)
    for (const auto& kv : o.summary) keys.insert(kv.first);
  // A parameter is a numeric column when all its values are numbers.
  std::vector<bool> numeric(s.parameters.size(), true);
  for (std::size_t p = 0; p < s.parameters.size(); ++p)
    for (const auto& v : s.parameters[p].values) numeric[p] = numeric[p] && v.is_number();

  // sweep.csv
  {
    const std::string path = dir + "/sweep.csv";
    std::ofstream f(path);
    if (!f) throw std::runtime_error("cannot write " + path);
    f << "run";
    for (const auto& p : s.parameters) f << "," << csv_cell(p.path);
    f << ",exit_code,wall_s";
    for (const auto& key : keys) f << "," << csv_cell(key);
    f << "\n";
    for (const auto& o : outcomes) {
      f << o.run;
      for (std::size_t p = 0; p < s.parameters.size(); ++p) f << "," << csv_cell(value_text(s.runs[o.run][p]));
      f << "," << o.exit_code << "," << number_text(o.wall_s);
      for (const auto& key : keys) {
        const auto it = o.summary.find(key);
        f << "," << (it == o.summary.end() ? std::string() : number_text(it->second));
      }
      f << "\n";
    }
    if (!f.flush()) throw std::runtime_error("cannot write " + path);
  }

  // sweep.h5
  const std::string path = dir + "/sweep.h5";
  h5::Id file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!file.valid()) throw std::runtime_error("HDF5: cannot create " + path);
  {
    h5::write_attr(file, "sweep_json", s.text);
    h5::write_attr(file, "sweep_file", s.file);
    h5::write_attr(file, "base_scene_json", s.base_text);
    h5::write_attr(file, "base_scene_file", s.base_file);
    h5::write_attr(file, "combine", s.combine);
    h5::write_attr(file, "threads_per_run", double(s.threads_per_run));
    h5::write_attr(file, "granupress_version", std::string(kVersion));
    h5::write_attr(file, "git_commit", std::string(kGitCommit));

    const hsize_t n = outcomes.size();
    h5::Id table = make_group(file, "table");
    std::vector<std::string> params;
    for (const auto& p : s.parameters) params.push_back(p.path);
    write_strings(table, "parameters", params, true);
    std::set<std::string> used;
    auto name_of = [&](const std::string& column) {
      std::string name = h5_name(column);
      while (used.count(name)) name = "summary_" + name;  // a summary key that clashes with a column of the sweep
      used.insert(name);
      return name;
    };
    std::vector<int> ints;
    for (const auto& o : outcomes) ints.push_back(int(o.run));
    h5::write_dataset(table, name_of("run"), ints.data(), n);
    for (std::size_t p = 0; p < s.parameters.size(); ++p) {
      if (numeric[p]) {
        std::vector<double> v;
        for (const auto& o : outcomes) v.push_back(s.runs[o.run][p].get<double>());
        h5::write_dataset(table, name_of(s.parameters[p].path), v.data(), n);
      } else {
        std::vector<std::string> v;
        for (const auto& o : outcomes) v.push_back(value_text(s.runs[o.run][p]));
        write_strings(table, name_of(s.parameters[p].path), v, false);
      }
    }
    ints.clear();
    for (const auto& o : outcomes) ints.push_back(o.exit_code);
    h5::write_dataset(table, name_of("exit_code"), ints.data(), n);
    std::vector<double> v;
    for (const auto& o : outcomes) v.push_back(o.wall_s);
    h5::write_dataset(table, name_of("wall_s"), v.data(), n);
    for (const auto& key : keys) {
      v.clear();
      for (const auto& o : outcomes) {
        const auto it = o.summary.find(key);
        v.push_back(it == o.summary.end() ? std::nan("") : it->second);
      }
      h5::write_dataset(table, name_of(key), v.data(), n);
    }
    table.reset();

    const h5::Id runs = make_group(file, "runs");
    for (const auto& o : outcomes) {
      const h5::Id g = make_group(runs, std::to_string(o.run));
      for (std::size_t p = 0; p < s.parameters.size(); ++p) {
        const json& val = s.runs[o.run][p];
        if (numeric[p]) h5::write_attr(g, s.parameters[p].path, val.get<double>());
        else h5::write_attr(g, s.parameters[p].path, value_text(val));
      }
      h5::write_attr(g, "exit_code", double(o.exit_code));
      h5::write_attr(g, "wall_s", o.wall_s);
      h5::write_attr(g, "message", o.message);
      for (const auto& [key, x] : o.summary) h5::write_attr(g, key, x);
      for (std::size_t c = 0; c < o.columns.size(); ++c)
        h5::write_dataset(g, h5_name(o.columns[c]), o.series[c].data(), o.series[c].size());
    }
  }
  file.close_checked("closing sweep.h5");
}

int sweep_rank() { return mpi_world_size() > 0 ? mpi_env_rank() : 0; }
int sweep_ranks() { return mpi_world_size(); }

void sweep_barrier() {
#ifdef GRANUPRESS_HAVE_MPI
  if (mpi_world_size() > 0) {
    ensure_mpi();
    MPI_Barrier(MPI_COMM_WORLD);
  }
#endif
}

int run_sweep(const SweepSpec& s, const SweepOptions& opt, std::ostream& out) {
  const int ranks = mpi_world_size();
  if (ranks == 0) return run_forked(s, opt, out);
  const bool lead = mpi_env_rank() == 0;
#ifdef GRANUPRESS_HAVE_MPI
  if (opt.processes > 0) {
    if (lead)
      std::cerr << "error: --processes does not go with mpirun: under mpirun the runs are spread over the " << ranks
                << " MPI ranks (run without mpirun to use worker processes)\n";
    return 2;
  }
  return run_mpi(s, opt, out);
#else
  if (ranks == 1) return run_forked(s, opt, out);  // one copy: nothing runs twice
  if (lead)
    std::cerr << "error: this granupress was built without MPI, so under mpirun each of the " << ranks
              << " copies would run the whole sweep: run \"granupress sweep\" without mpirun (--processes P spreads "
                 "the runs over P worker processes), or rebuild with MPI (Debian: libopenmpi-dev)\n";
  return 1;
#endif
}

}  // namespace gp
