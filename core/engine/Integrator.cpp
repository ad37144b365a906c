#include "core/engine/Integrator.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

namespace gp {

double kick_drift(System& s) {
  Particles& p = s.p;
  const int n = int(p.size());
  const double dt = s.dt, h = 0.5 * s.dt;
  Vec3* __restrict x = p.x.data();
  Vec3* __restrict v = p.v.data();
  Vec3* __restrict w = p.w.data();
  const Vec3* __restrict f = p.f.data();
  const Vec3* __restrict t = p.t.data();
  const double* __restrict im = p.inv_m.data();
  const double* __restrict ii = p.inv_inertia.data();
  const Vec3* __restrict x0 = s.search.x_at_build.data();
  double maxd2 = 0;
#pragma omp parallel for schedule(static) reduction(max : maxd2)
  for (int i = 0; i < n; ++i) {
    v[i] += f[i] * (h * im[i]);
    w[i] += t[i] * (h * ii[i]);
    x[i] += v[i] * dt;
    maxd2 = std::max(maxd2, norm2(x[i] - x0[i]));
  }
  return maxd2;
}

void kick(System& s) {
  Particles& p = s.p;
  const int n = int(p.size());
  const double h = 0.5 * s.dt;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    p.v[i] += p.f[i] * (h * p.inv_m[i]);
    p.w[i] += p.t[i] * (h * p.inv_inertia[i]);
  }
}

namespace {

// Distance left to travel in a stage that ends at a place (infinity when it ends otherwise).
double remaining_travel(const Wall& w, const MotionStage& st) {
  switch (st.until) {
    case MotionStage::Until::Travel: return st.value - norm(w.point - w.motion.stage_start);
    case MotionStage::Until::Coordinate: {
      const double vax = st.velocity[st.axis];
      if (vax == 0) return 1e300;
      const double along = (st.value - w.point[st.axis]) / vax;  // time to reach the coordinate
      return along <= 0 ? 0.0 : along * norm(st.velocity);
    }
    default: return 1e300;
  }
}

}  // namespace

void move_walls(System& s) {
  double travel = 0;
  for (Wall& w : s.walls) {
    w.velocity = {};
    const MotionStage* st = w.motion.active();
    if (!st) continue;
    Vec3 disp{};
    if (st->kind == MotionStage::Kind::Move) {
      w.velocity = st->velocity;
      disp = st->velocity * s.dt;
      const double left = remaining_travel(w, *st), len = norm(disp);
      if (len > 0 && left < len) disp *= std::max(left, 0.0) / len;
    } else if (st->kind == MotionStage::Kind::Servo) {
      // Proportional-integral control on the normal force of the last force pass: full speed along
      // the normal (into the particles) when nothing touches, back out above the target; the
      // integral term carries a steady drift (a sample that dilates while sheared) without the
      // lag a proportional servo needs for it. With a gain, the proportional speed is the one at
      // which the wall's contact springs (stiffness k, measured in the force pass) would remove
      // that fraction of the error in one step, so the loop gain does not depend on the material;
      // a fixed speed scale instead overshoots on stiff beds (a loop gain k v dt / F above 1).
      MotionStage& sv = w.motion.stages[w.motion.current];
      const double ferr = sv.force - w.normal_force;
      double err;  // proportional speed / servo speed
      if (sv.gain > 0)
        err = w.normal_stiffness > 0 ? std::clamp(sv.gain * ferr / (w.normal_stiffness * s.dt * sv.speed), -1.0, 1.0)
                                     : (ferr > 0 ? 1.0 : -1.0);
      else
        err = std::clamp(ferr / sv.force, -1.0, 1.0);
      if (sv.integral_time > 0) sv.integral = std::clamp(sv.integral + err * s.dt / sv.integral_time, -1.0, 1.0);
      w.velocity = sv.velocity + w.normal * (sv.speed * std::clamp(err + sv.integral, -1.0, 1.0));
      disp = w.velocity * s.dt;
    } else if (st->kind == MotionStage::Kind::MoveBack) {
      const Vec3 to = w.initial_point - w.point;
      const double dist = norm(to);
      if (dist > 0) {
        w.velocity = to * (st->speed / dist);
        disp = w.velocity * s.dt;
        if (norm(disp) > dist) disp = to;
      }
    }
    w.point += disp;
    w.motion.stage_time += s.dt;
    w.motion.travelled_since_rebuild += norm(disp);
    travel = std::max(travel, w.motion.travelled_since_rebuild);
  }
  s.wall_travel = travel;
  update_wall_partners(s.walls);
}

void advance_wall_stages(System& s) {
  for (Wall& w : s.walls) {
    const MotionStage* st = w.motion.active();
    if (!st) continue;
    bool end = false;
    switch (st->kind) {
      case MotionStage::Kind::MoveBack:
        end = norm2(w.point - w.initial_point) == 0.0 || (st->until == MotionStage::Until::Time && w.motion.stage_time >= st->value);
        break;
      default:
        switch (st->until) {
          case MotionStage::Until::Forever: break;
          case MotionStage::Until::Time: end = w.motion.stage_time >= st->value * (1 - 1e-12); break;
          case MotionStage::Until::Force: end = w.normal_force >= st->value; break;
          case MotionStage::Until::Travel:
          // Ends when less than a millionth of a step's travel is left (round-off of the landing).
          case MotionStage::Until::Coordinate: end = remaining_travel(w, *st) <= 1e-6 * norm(st->velocity) * s.dt; break;
        }
    }
    if (end) w.motion.end_stage(w.point);
  }
}

namespace {

// Erases the bonds with an end whose new number (inv) is -1 (a removed particle).
void drop_bonds_of_removed(BondList& b, const std::vector<int>& inv) {
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (inv[b.i[k]] >= 0 && inv[b.j[k]] >= 0) kept.push_back(k);
  b.for_each_array([&](const char*, auto& a) {
    for (std::size_t n = 0; n < kept.size(); ++n) a[n] = a[kept[n]];
    a.resize(kept.size());
  });
}

// Bonds in the order of their first particle, then their second: the bond loop then walks the
// particles (sorted in space) nearly in order, and the bonds of one particle lie together. Nothing
// keeps a bond's number across a rebuild (the pair list's bond marks are made after the sort).
void sort_bonds(BondList& b) {
  const std::size_t nb = b.size();
  std::vector<int> order(nb);
  for (std::size_t k = 0; k < nb; ++k) order[k] = int(k);
  std::sort(order.begin(), order.end(), [&](int u, int v) { return b.i[u] < b.i[v] || (b.i[u] == b.i[v] && b.j[u] < b.j[v]); });
  b.for_each_array([&](const char*, auto& a) {
    auto sorted = a;
    for (std::size_t k = 0; k < nb; ++k) sorted[k] = a[order[k]];
    a.swap(sorted);
  });
}

// Puts old particle order[k] into slot k (particles not in order are dropped, with their pairs,
// bonds and wall contacts), and renumbers pair, bond and wall histories to match. A swapped pair
// flips the sign of its history (it is stored as "i relative to j").
void reorder_particles(System& s, const std::vector<int>& order) {
  Particles& p = s.p;
  const int n = int(p.size());
  const int m = int(order.size());
  std::vector<int> inv(n, -1);
  for (int k = 0; k < m; ++k) inv[order[k]] = k;
  p.permute(order);

  // Pair histories in the new numbering, sorted by (first, second), as the merge in build() expects.
  PairList& pl = s.pairs;
  struct Entry { int a, b; ContactState st; };
  std::vector<Entry> e;
  e.reserve(pl.size());
  for (std::size_t k = 0; k < pl.size(); ++k) {
    const ContactState& c = pl.state[k];
    if (norm2(c.xi) == 0 && norm2(c.mr) == 0) continue;  // nothing to carry over
    int a = inv[pl.first[k]], b = inv[pl.second[k]];
    if (a < 0 || b < 0) continue;  // a removed particle's
    ContactState st = c;
    if (a > b) { std::swap(a, b); st.xi = -st.xi; st.mr = -st.mr; }
    e.push_back({a, b, st});
  }
  std::sort(e.begin(), e.end(), [](const Entry& u, const Entry& v) { return u.a < v.a || (u.a == v.a && u.b < v.b); });
  pl.offset.assign(m + 1, 0);
  pl.first.resize(e.size());
  pl.second.resize(e.size());
  pl.state.resize(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    pl.offset[e[k].a + 1]++;
    pl.first[k] = e[k].a;
    pl.second[k] = e[k].b;
    pl.state[k] = e[k].st;
  }
  for (int i = 0; i < m; ++i) pl.offset[i + 1] += pl.offset[i];

  // Bonds in the new numbering; a swapped bond flips its stored vectors (they belong to "i").
  BondList& b = s.bonds;
  if (m < n) drop_bonds_of_removed(b, inv);
  for (std::size_t k = 0; k < b.size(); ++k) {
    int a = inv[b.i[k]], c = inv[b.j[k]];
    if (a > c) {
      std::swap(a, c);
      b.normal[k] = -b.normal[k];
      b.tangential[k] = -b.tangential[k];
      b.torsion[k] = -b.torsion[k];
      b.bending[k] = -b.bending[k];
    }
    b.i[k] = a;
    b.j[k] = c;
  }
  sort_bonds(b);

  // Clump members in the new numbering (remove_particles takes whole clumps out).
  ClumpList& cl = s.clumps;
  if (cl.size()) {
    if (m < n) {
      ClumpList kept;
      kept.offset = {0};
      std::vector<int> new_id(cl.size(), -1);
      for (std::size_t k = 0; k < cl.size(); ++k) {
        if (inv[cl.member[cl.offset[k]]] < 0) continue;
        new_id[k] = int(kept.size());
        kept.x.push_back(cl.x[k]); kept.v.push_back(cl.v[k]); kept.L.push_back(cl.L[k]);
        kept.f.push_back(cl.f[k]); kept.t.push_back(cl.t[k]);
        kept.q.insert(kept.q.end(), cl.q.begin() + 4 * k, cl.q.begin() + 4 * k + 4);
        kept.m.push_back(cl.m[k]); kept.inertia.push_back(cl.inertia[k]);
        for (int q = cl.offset[k]; q < cl.offset[k + 1]; ++q) { kept.member.push_back(cl.member[q]); kept.body.push_back(cl.body[q]); }
        kept.offset.push_back(int(kept.member.size()));
      }
      cl = std::move(kept);
      for (int& c : p.clump)
        if (c >= 0) c = new_id[c];
    }
    for (int& i : cl.member) i = inv[i];
  }

  for (WallContactList& wl : s.wall_contacts) {
    std::vector<std::pair<int, ContactState>> c;
    c.reserve(wl.particle.size());
    for (std::size_t q = 0; q < wl.particle.size(); ++q)
      if (inv[wl.particle[q]] >= 0) c.push_back({inv[wl.particle[q]], wl.state[q]});
    std::sort(c.begin(), c.end(), [](const auto& u, const auto& v) { return u.first < v.first; });
    wl.particle.resize(c.size());
    wl.state.resize(c.size());
    for (std::size_t q = 0; q < c.size(); ++q) { wl.particle[q] = c[q].first; wl.state[q] = c[q].second; }
  }
}

// Sorts the particles by the cell they lie in (cells of the neighbour grid, z slowest).
void sort_particles(System& s) {
  Particles& p = s.p;
  const int n = int(p.size());
  if (n < 2) return;
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  double rmax = 0;
  for (int i = 0; i < n; ++i) {
    rmax = std::max(rmax, p.r[i]);
    for (int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], p.x[i][d]); hi[d] = std::max(hi[d], p.x[i][d]); }
  }
  const double h = 2 * rmax + s.search.skin;
  // Cells per axis at most 2^20, so that a key stays below 2^60 even for a bed that has flown apart
  // (an unstable run, before the monitor stops it); a NaN coordinate goes to cell 0.
  constexpr long kMaxCells = 1L << 20;
  auto cells = [&](double extent) {
    const double c = std::floor(extent / h) + 1;
    return c < double(kMaxCells) ? long(c) : kMaxCells;
  };
  auto cell = [&](double x, double x0, long count) {
    const double c = std::floor((x - x0) / h);
    return c >= 0 ? (c < double(count) ? long(c) : count - 1) : 0L;
  };
  const long nx = cells(hi.x - lo.x), ny = cells(hi.y - lo.y), nz = cells(hi.z - lo.z);
  std::vector<long> key(n);
  for (int i = 0; i < n; ++i)
    key[i] = (cell(p.x[i].z, lo.z, nz) * ny + cell(p.x[i].y, lo.y, ny)) * nx + cell(p.x[i].x, lo.x, nx);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  bool identity = true;
  for (int i = 0; i < n && identity; ++i) identity = order[i] == i;
  if (identity) return;
  reorder_particles(s, order);
}

}  // namespace

void whole_clumps(const System& s, std::vector<char>& gone) {
  if (!s.clumps.size()) return;
  std::vector<char> clump_gone(s.clumps.size(), 0);
  for (std::size_t i = 0; i < s.p.size(); ++i)
    if (gone[i] && s.p.clump[i] >= 0) clump_gone[s.p.clump[i]] = 1;
  for (std::size_t i = 0; i < s.p.size(); ++i)
    if (s.p.clump[i] >= 0 && clump_gone[s.p.clump[i]]) gone[i] = 1;
}

long remove_particles(System& s, const std::vector<char>& gone_asked) {
  std::vector<char> gone = gone_asked;
  whole_clumps(s, gone);
  std::vector<int> order;
  order.reserve(s.p.size());
  for (int i = 0; i < int(s.p.size()); ++i)
    if (!gone[i]) order.push_back(i);
  const long removed = long(s.p.size()) - long(order.size());
  if (removed == 0) return 0;
  reorder_particles(s, order);
  s.particles_removed += removed;
  rebuild_neighbors(s);
  return removed;
}

void constrain_to_plane(System& s) {
  Particles& p = s.p;
  const int n = int(p.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    p.f[i].y = 0;
    p.t[i].x = 0;
    p.t[i].z = 0;
  }
}

void rebuild_neighbors(System& s) {
  if (s.sort_particles) sort_particles(s);
  s.search.build(s.p, s.pairs, omp_get_max_threads(), &s.bonds);
  const double skin = s.search.skin;
  s.wall_contacts.resize(s.walls.size());
  for (std::size_t k = 0; k < s.walls.size(); ++k) {
    const Wall& w = s.walls[k];
    WallContactList& old = s.wall_contacts[k];
    WallContactList nw;
    for (int i = 0; i < int(s.p.size()); ++i) {
      double dist;
      Vec3 n;
      if (w.distance(s.p.x[i], dist, n) && dist < s.p.r[i] + skin) nw.particle.push_back(i);
    }
    nw.state.assign(nw.particle.size(), ContactState{});
    std::size_t a = 0, b = 0;
    while (a < nw.particle.size() && b < old.particle.size()) {
      if (nw.particle[a] < old.particle[b]) ++a;
      else if (nw.particle[a] > old.particle[b]) ++b;
      else { nw.state[a] = old.state[b]; ++a; ++b; }
    }
    old = std::move(nw);
  }
  for (Wall& w : s.walls) w.motion.travelled_since_rebuild = 0;
  s.wall_travel = 0;
}

void step(System& s, ForceKernel& kernel, BondKernel* bonds) {
  // Wall-clock marks between the phases (omp_get_wtime: tens of ns, against steps of 0.1-100 ms).
  PhaseTimes& pt = s.times;
  double t0 = omp_get_wtime();
  double maxd2 = kick_drift(s);
  if (s.clumps.size()) maxd2 = std::max(maxd2, clumps_kick_drift(s));
  move_walls(s);
  double t1 = omp_get_wtime();
  pt.integration += t1 - t0;
  const double half = 0.5 * s.search.skin;
  if (std::sqrt(maxd2) + s.wall_travel > half) {
    rebuild_neighbors(s);
    t0 = omp_get_wtime();
    pt.neighbours += t0 - t1;
    t1 = t0;
  }
  kernel.compute(s);
  t0 = omp_get_wtime();
  pt.contacts += t0 - t1;
  if (bonds) {
    bonds->compute(s);
    t1 = omp_get_wtime();
    pt.bonds += t1 - t0;
    t0 = t1;
  }
  if (s.planar) constrain_to_plane(s);
  kick(s);
  if (s.clumps.size()) clumps_kick(s);
  s.time += s.dt;
  s.step++;
  advance_wall_stages(s);
  pt.integration += omp_get_wtime() - t0;
}

double kinetic_energy(const System& s) {
  const Particles& p = s.p;
  double e = 0;
  const int n = int(p.size());
  if (s.clumps.size()) {  // members move with their clump: its energy, not theirs
#pragma omp parallel for reduction(+ : e)
    for (int i = 0; i < n; ++i)
      if (p.clump[i] < 0 && p.inv_inertia[i] > 0) e += 0.5 * p.m[i] * norm2(p.v[i]) + 0.5 / p.inv_inertia[i] * norm2(p.w[i]);
    return e + clumps_kinetic_energy(s);
  }
#pragma omp parallel for reduction(+ : e)
  // A fixed particle (1/I = 0) is at rest: no energy (and 0.5 / 0 * 0 would be NaN).
  for (int i = 0; i < n; ++i)
    if (p.inv_inertia[i] > 0) e += 0.5 * p.m[i] * norm2(p.v[i]) + 0.5 / p.inv_inertia[i] * norm2(p.w[i]);
  return e;
}

double gravity_potential(const System& s) {
  double e = 0;
  for (std::size_t i = 0; i < s.p.size(); ++i) e -= s.p.m[i] * dot(s.gravity, s.p.x[i]);
  return e;
}

}  // namespace gp
