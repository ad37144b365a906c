#include "core/io/Checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <type_traits>

#include "core/io/Hdf5.hpp"

#include "Version.hpp"

namespace gp {

namespace {

// Every array of the state, named once: the writer and the reader walk the same list.
template <class Sys, class F>
void visit_arrays(Sys& s, F&& f) {
  s.p.for_each_array([&](const char* name, auto& a) { f(std::string("particles/") + name, a); });
  auto& c = s.clumps;
  f("clumps/x", c.x); f("clumps/v", c.v); f("clumps/L", c.L); f("clumps/f", c.f); f("clumps/t", c.t); f("clumps/q", c.q);
  f("clumps/m", c.m); f("clumps/inertia", c.inertia); f("clumps/offset", c.offset); f("clumps/member", c.member);
  f("clumps/body", c.body);
  s.bonds.for_each_array([&](const char* name, auto& a) { f(std::string("bonds/") + name, a); });
  auto& q = s.pairs;
  f("pairs/offset", q.offset); f("pairs/first", q.first); f("pairs/second", q.second); f("pairs/state", q.state);
  f("pairs/block", q.block); f("pairs/cross_slot", q.cross_slot); f("pairs/cross_pair", q.cross_pair);
  f("pairs/cross_offset", q.cross_offset); f("pairs/bond", q.bond);
  f("search/x_at_build", s.search.x_at_build);
  for (std::size_t w = 0; w < s.wall_contacts.size(); ++w) {
    f("wall_contacts/" + std::to_string(w) + "/particle", s.wall_contacts[w].particle);
    f("wall_contacts/" + std::to_string(w) + "/state", s.wall_contacts[w].state);
  }
}

// The scalars of the System, in one fixed order.
template <class Sys, class F>
void visit_scalars(Sys& s, F&& f) {
  f("gravity_x", s.gravity.x); f("gravity_y", s.gravity.y); f("gravity_z", s.gravity.z);
  f("dt", s.dt); f("time", s.time); f("wall_travel", s.wall_travel); f("mass_scale", s.mass_scale);
  f("solid_mass", s.solid_mass); f("water_mass", s.water_mass); f("solid_volume", s.solid_volume);
  f("skin", s.search.skin);
}

// A wall's changing state (geometry, motion stage) as numbers; stage labels go separately.
std::vector<double> wall_numbers(const Wall& w) {
  std::vector<double> v;
  auto put = [&](const Vec3& a) { v.insert(v.end(), {a.x, a.y, a.z}); };
  put(w.point); put(w.normal); v.insert(v.end(), {w.radius, w.axial_min, w.axial_max});
  put(w.initial_point); put(w.velocity); put(w.force);
  v.insert(v.end(), {w.normal_force, double(w.contacts), w.power, w.normal_stiffness});
  const WallMotion& m = w.motion;
  v.insert(v.end(), {double(m.current), m.stage_time});
  put(m.stage_start);
  v.insert(v.end(), {m.travelled_since_rebuild, double(m.stages.size())});
  for (const MotionStage& st : m.stages) {
    v.insert(v.end(), {double(int(st.kind)), double(int(st.until)), double(st.axis)});
    put(st.velocity);
    v.insert(v.end(), {st.speed, st.value, st.force, st.integral_time, st.integral, st.gain});
  }
  return v;
}

// format 1 (before servo stages) has no servo force, integral time and integral per stage; format 2
// (before stiffness-gain servos) no wall stiffness and no servo gain.
void set_wall(Wall& w, const std::vector<double>& v, const std::vector<std::string>& labels, const std::string& file, int format) {
  std::size_t k = 0;
  auto get = [&]() {
    if (k >= v.size()) throw std::runtime_error(file + ": wall \"" + w.name + "\": truncated state");
    return v[k++];
  };
  auto get3 = [&](Vec3& a) { a.x = get(); a.y = get(); a.z = get(); };
  get3(w.point); get3(w.normal); w.radius = get(); w.axial_min = get(); w.axial_max = get();
  get3(w.initial_point); get3(w.velocity); get3(w.force);
  w.normal_force = get(); w.contacts = int(get()); w.power = get();
  if (format >= 3) w.normal_stiffness = get();
  WallMotion& m = w.motion;
  m.current = int(get()); m.stage_time = get();
  get3(m.stage_start);
  m.travelled_since_rebuild = get();
  const std::size_t n = std::size_t(get());
  m.stages.assign(n, {});
  for (std::size_t q = 0; q < n; ++q) {
    MotionStage& st = m.stages[q];
    st.kind = MotionStage::Kind(int(get()));
    st.until = MotionStage::Until(int(get()));
    st.axis = int(get());
    get3(st.velocity);
    st.speed = get();
    st.value = get();
    if (format >= 2) {
      st.force = get();
      st.integral_time = get();
      st.integral = get();
    }
    if (format >= 3) st.gain = get();
    st.label = q < labels.size() ? labels[q] : "";
  }
}

std::string join_lines(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}
std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> v;
  std::size_t a = 0;
  while (a < s.size()) {
    const std::size_t b = s.find('\n', a);
    v.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return v;
}

double attr_number(hid_t obj, const std::string& name, const std::string& file) {
  if (H5Aexists(obj, name.c_str()) <= 0) throw std::runtime_error(file + ": checkpoint attribute " + name + " missing");
  const h5::Id a(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  double v = 0;
  if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) < 0) throw std::runtime_error(file + ": checkpoint attribute " + name + " unreadable");
  return v;
}

hid_t group_path(hid_t f, const std::string& path) {
  // Creates the groups on the way to a dataset ("a/b/c": a and a/b).
  for (std::size_t pos = path.find('/'); pos != std::string::npos; pos = path.find('/', pos + 1)) {
    const std::string g = path.substr(0, pos);
    if (H5Lexists(f, g.c_str(), H5P_DEFAULT) <= 0) h5::create_group(f, g).reset();
  }
  return f;
}

}  // namespace

double parse_duration_seconds(const std::string& text) {
  const std::string allowed = "\"" + text + "\": give a duration above zero as seconds, or with a unit: 30s, 10m, 2h";
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument(allowed);
  }
  const std::string unit = text.substr(used);
  const double scale = unit.empty() || unit == "s" ? 1 : unit == "m" ? 60 : unit == "h" ? 3600 : -1;
  if (scale < 0 || !std::isfinite(v) || !(v > 0)) throw std::invalid_argument(allowed);
  return v * scale;
}

void write_checkpoint(const std::string& path, const System& s, const Checkpoint& c) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::write_file_atomically(path, [&](hid_t f) {
    h5::write_attr(f, "format", "granupress checkpoint 3");
    h5::write_attr(f, "scene_json", c.scene_text);
    h5::write_attr(f, "scene_file", c.scene_file);
    h5::write_attr(f, "granupress_version", kVersion);
    h5::write_attr(f, "git_commit", kGitCommit);
    h5::write_attr(f, "threads", c.threads);
    h5::write_attr(f, "checkpoint_every_s", c.checkpoint_every_s);
    h5::write_attr(f, "step", double(s.step));
    h5::write_attr(f, "rebuilds", double(s.search.rebuilds));
    h5::write_attr(f, "bonds_broken", double(s.bonds_broken));
    h5::write_attr(f, "particles_removed", double(s.particles_removed));
    h5::write_attr(f, "contacts_pp", double(s.contacts_pp));
    {
      const h5::Id g = h5::create_group(f, "scalars");
      visit_scalars(s, [&](const char* name, double v) { h5::write_attr(g, name, v); });
    }
    visit_arrays(s, [&](const std::string& name, const auto& a) {
      using T = typename std::decay_t<decltype(a)>::value_type;
      static_assert(std::is_trivially_copyable_v<T>);
      group_path(f, name);
      h5::write_bytes(f, name, a.data(), a.size() * sizeof(T));
    });
    for (std::size_t w = 0; w < s.walls.size(); ++w) {
      const std::string name = "walls/" + std::to_string(w);
      group_path(f, name + "/state");
      const std::vector<double> v = wall_numbers(s.walls[w]);
      h5::write_dataset(f, name + "/state", v.data(), v.size());
      std::vector<std::string> labels;
      for (const auto& st : s.walls[w].motion.stages) labels.push_back(st.label);
      const h5::Id wg = h5::open_group(f, name);
      h5::write_attr(wg, "name", s.walls[w].name);
      h5::write_attr(wg, "stage_labels", join_lines(labels));
    }
    {
      const h5::Id g = h5::create_group(f, "run_loop");
      const RunLoopState& L = c.loop;
      h5::write_attr(g, "e_kin0", L.e_kin0); h5::write_attr(g, "e_el0", L.e_el0); h5::write_attr(g, "pe0", L.pe0);
      h5::write_attr(g, "wall_work_in", L.wall_work_in); h5::write_attr(g, "next_series", L.next_series);
      h5::write_attr(g, "next_snap", L.next_snap); h5::write_attr(g, "wall_seconds", L.wall_seconds);
      h5::write_attr(g, "resumes", L.resumes);
      h5::write_dataset(g, "controller", c.controller.data(), c.controller.size());
    }
    const h5::Id g = h5::create_group(f, "results");
    const auto& rows = c.results.rows;
    const std::size_t cols = rows.empty() ? 0 : rows.front().size();
    std::vector<double> flat;
    flat.reserve(rows.size() * cols);
    for (const auto& r : rows) flat.insert(flat.end(), r.begin(), r.end());
    h5::write_dataset(g, "rows", flat.data(), rows.size(), std::max<std::size_t>(cols, 1));
    h5::write_attr(g, "columns", double(cols));
    std::vector<double> snaps;
    std::vector<std::string> labels;
    for (const auto& sn : c.results.snaps) {
      snaps.insert(snaps.end(), {double(sn.index), sn.time, double(sn.n), double(sn.nbonds)});
      labels.push_back(sn.label);
    }
    h5::write_dataset(g, "snapshots", snaps.data(), c.results.snaps.size(), 4);
    h5::write_attr(g, "snapshot_labels", join_lines(labels));
  });
}

// 3 for this version's checkpoints; 2 (before servo gains) and 1 (before servo stages) are read as well.
int checkpoint_format(hid_t f, const std::string& path) {
  const std::string format = h5::read_attr(f, "format");
  if (format == "granupress checkpoint 3") return 3;
  if (format == "granupress checkpoint 2") return 2;
  if (format == "granupress checkpoint 1") return 1;
  throw std::runtime_error(path + ": not a granupress checkpoint (attribute \"format\")");
}

Checkpoint read_checkpoint(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no checkpoint here (run with --checkpoint-every, or stop a run with Ctrl-C)");
  const h5::Id f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) throw std::runtime_error(path + ": not a readable HDF5 file");
  Checkpoint c;
  {
    checkpoint_format(f, path);
    c.scene_text = h5::read_attr(f, "scene_json");
    c.scene_file = h5::read_attr(f, "scene_file");
    c.version = h5::read_attr(f, "granupress_version");
    c.git_commit = h5::read_attr(f, "git_commit");
    c.threads = int(attr_number(f, "threads", path));
    c.checkpoint_every_s = attr_number(f, "checkpoint_every_s", path);
    {
      const h5::Id g(H5Gopen2(f, "run_loop", H5P_DEFAULT));
      if (!g.valid()) throw std::runtime_error(path + ": no /run_loop");
      RunLoopState& L = c.loop;
      L.e_kin0 = attr_number(g, "e_kin0", path); L.e_el0 = attr_number(g, "e_el0", path); L.pe0 = attr_number(g, "pe0", path);
      L.wall_work_in = attr_number(g, "wall_work_in", path); L.next_series = attr_number(g, "next_series", path);
      L.next_snap = attr_number(g, "next_snap", path); L.wall_seconds = attr_number(g, "wall_seconds", path);
      L.resumes = int(attr_number(g, "resumes", path));
      c.controller = h5::read_dataset(g, "controller");
    }
    const h5::Id g(H5Gopen2(f, "results", H5P_DEFAULT));
    if (!g.valid()) throw std::runtime_error(path + ": no /results");
    const std::size_t cols = std::size_t(attr_number(g, "columns", path));
    const std::vector<double> flat = h5::read_dataset(g, "rows");
    if (cols > 0) {
      if (flat.size() % cols) throw std::runtime_error(path + ": /results/rows is not a whole number of rows");
      for (std::size_t r = 0; r < flat.size() / cols; ++r) c.results.rows.emplace_back(flat.begin() + r * cols, flat.begin() + (r + 1) * cols);
    }
    const std::vector<double> snaps = h5::read_dataset(g, "snapshots");
    const std::vector<std::string> labels = split_lines(h5::read_attr(g, "snapshot_labels"));
    for (std::size_t k = 0; k + 3 < snaps.size(); k += 4) {
      Results::SnapInfo sn;
      sn.index = int(snaps[k]);
      sn.time = snaps[k + 1];
      sn.n = std::size_t(snaps[k + 2]);
      sn.nbonds = std::size_t(snaps[k + 3]);
      if (k / 4 < labels.size()) sn.label = labels[k / 4];
      c.results.snaps.push_back(sn);
    }
  }
  return c;
}

void restore_state(const std::string& path, System& s) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const h5::Id f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) throw std::runtime_error(path + ": not a readable HDF5 file");
  {
    const int format = checkpoint_format(f, path);
    const std::size_t n = s.p.size(), nb = s.bonds.size(), nw = s.walls.size();
    s.step = long(attr_number(f, "step", path));
    s.search.rebuilds = long(attr_number(f, "rebuilds", path));
    s.bonds_broken = long(attr_number(f, "bonds_broken", path));
    s.particles_removed = format >= 3 ? long(attr_number(f, "particles_removed", path)) : 0;
    s.contacts_pp = int(attr_number(f, "contacts_pp", path));
    {
      const h5::Id g(H5Gopen2(f, "scalars", H5P_DEFAULT));
      if (!g.valid()) throw std::runtime_error(path + ": no /scalars");
      visit_scalars(s, [&](const char* name, double& v) { v = attr_number(g, name, path); });
    }
    s.wall_contacts.resize(nw);
    visit_arrays(s, [&](const std::string& name, auto& a) {
      using T = typename std::decay_t<decltype(a)>::value_type;
      // Checkpoints written before clumps have none: every particle a free sphere.
      if ((name == "particles/clump" || name.rfind("clumps/", 0) == 0) && !h5::exists(f, name)) {
        a.clear();
        if constexpr (std::is_arithmetic_v<T>) {
          if (name == "particles/clump") a.assign(n, T(-1));
          if (name == "clumps/offset") a.assign(1, T(0));
        }
        return;
      }
      const std::vector<unsigned char> bytes = h5::read_bytes(f, name);
      if (bytes.size() % sizeof(T)) throw std::runtime_error(path + ": " + name + " has a size that does not fit its type");
      a.resize(bytes.size() / sizeof(T));
      if (!bytes.empty()) std::memcpy(a.data(), bytes.data(), bytes.size());
    });
    // Particles the run took out (and their bonds) are not in the checkpoint.
    if (s.p.size() + std::size_t(s.particles_removed) != n || (s.particles_removed == 0 && s.bonds.size() != nb))
      throw std::runtime_error(path + ": the checkpoint holds " + std::to_string(s.p.size()) + " particles (" +
                               std::to_string(s.particles_removed) + " removed) and " + std::to_string(s.bonds.size()) +
                               " bonds, the scene makes " + std::to_string(n) + " and " + std::to_string(nb));
    for (std::size_t w = 0; w < nw; ++w) {
      const std::string name = "walls/" + std::to_string(w);
      if (!h5::exists(f, name + "/state")) throw std::runtime_error(path + ": no " + name + " (the scene has " + std::to_string(nw) + " walls)");
      const h5::Id wg = h5::open_group(f, name);
      const std::string wname = h5::read_attr(wg, "name");
      const std::vector<std::string> labels = split_lines(h5::read_attr(wg, "stage_labels"));
      if (wname != s.walls[w].name) throw std::runtime_error(path + ": wall " + std::to_string(w) + " is \"" + wname + "\" in the checkpoint, \"" + s.walls[w].name + "\" in the scene");
      set_wall(s.walls[w], h5::read_dataset(f, name + "/state"), labels, path, format);
    }
    update_wall_partners(s.walls);  // where a shear cell's other ring now is
  }
}

}  // namespace gp
