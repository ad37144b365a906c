// How the history gets into CVODE (see the header for what is covered).
//
// State: y = [x, v, w (3n each), xi of each contact slot (3 per slot), each bond's tangential
// displacement, torsion moment, bending moment (3 each) and plastic strain (1)].
//
// Rates: the explicit updates' limits as dt -> 0 (models/HertzMindlin.hpp, models/ElasticPlasticBond.hpp):
//   contact, sticking:  xi' = vt - n (xi . n')              (the projection onto the turning tangent plane)
//   contact, sliding:   xi' = vt - xh (vt . xh) + c' xh - n (xi . n'),  xh = xi/|xi|, |xi| = c = mu Fn/St
//                       (the cap: the trial xi + vt dt is shortened back to c every step)
//   bond:               u' = Omega x u + (the model's rate),  Omega = n x n' + n (w_i + w_j).n / 2
//                       (the stored vectors turn with the bond and spin with the particles' mean spin)
//                       tangential: + vt (- the outward part while capped), torsion: - wn G J/L0,
//                       bending: - wt E I/L0, plastic strain: + strain rate while yielding.
// Switches are roots of functions of the state (three per contact slot and per bond): CVODE stops
// at each, the mode changes and CVODE restarts from there.
//
// GP_REFERENCE_TRACE=1 prints each located switch (time, root index, direction) to stderr.
//
// Forces: the kernels see the state through their history arrays, with dt = 0 (no increment). A
// sliding contact hands them xi scaled to just above c, so that the kernel takes its capped branch:
// the spring carries exactly mu Fn along -xh, and the kernel adds the tangential damping and caps
// the sum at mu Fn (models/HertzMindlin.hpp). The spring's own limit |xi| <= c, which is what the
// switches follow, does not depend on the damping.
#include "core/engine/ReferenceIntegrator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "core/engine/Integrator.hpp"
#include "models/BondKinematics.hpp"
#include "models/ElasticPlasticBond.hpp"
#include "models/HertzMindlin.hpp"

namespace gp {

namespace {

enum class Friction : signed char { Out, Stick, Slide, Loose };  // Loose: touching with Fn <= 0
enum class Normal : signed char { Elastic, YieldTension, YieldCompression };

struct ContactSlot {
  int i = -1, j = -1;         // j < 0: a wall contact
  int wall = -1, index = -1;  // the wall and the place in its contact list, or -1 and the pair index
  int prm = 0;
  bool bonded = false;        // an intact bond replaces the contact (contact_between_bonded off): no contact force
  Friction mode = Friction::Out;
  // from the last evaluation
  ContactKinematics k{};
  Vec3 ndot;
  bool touching = false;
  double c = 0, c_dot = 0, fn_raw = 0, fn_scale = 0, vn_dot = 0;  // fn_scale: |elastic| + |damping| part of Fn
};

struct BondSlot {
  Friction tangential = Friction::Stick;  // Stick or Slide (on the cap tau_y)
  Normal normal = Normal::Elastic;
  BondKinematics k{};
  double strain_rate = 0;
};

Vec3 get(const double* y, std::size_t o) { return {y[o], y[o + 1], y[o + 2]}; }
void put(double* y, std::size_t o, const Vec3& v) { y[o] = v.x; y[o + 1] = v.y; y[o + 2] = v.z; }
Vec3 direction(const Vec3& a, const Vec3& fallback) {
  const double l = norm(a);
  if (l > 0) return a / l;
  const double f = norm(fallback);
  return f > 0 ? fallback / f : Vec3{};
}
bool finite(double v) { return std::isfinite(v); }

struct Problem {
  System* s = nullptr;
  ForceKernel* contacts = nullptr;
  BondKernel* bonds = nullptr;
  bool plastic = false;
  std::vector<HertzMindlin::Params> prm;
  std::vector<ContactSlot> cs;
  std::vector<BondSlot> bs;
  std::size_t n = 0, off_xi = 0, off_bond = 0, size = 0;
  std::vector<double> scratch;
  double tau = 0;  // a contact that starts with c > |vt| tau sticks (see enter)
  double rate_scale = 0;  // the largest bond strain rate at the last restart (the scale of the unloading switch)
  long rhs = 0;

  ContactState& history(const ContactSlot& q) {
    return q.j >= 0 ? s->pairs.state[q.index] : s->wall_contacts[q.wall].state[q.index];
  }

  // The contact's kinematics as the force kernel computes them, and the turning rate of its normal.
  void geometry(ContactSlot& q) {
    const Particles& p = s->p;
    const int i = q.i;
    if (q.j >= 0) {
      const int j = q.j;
      const Vec3 d = p.x[j] - p.x[i];
      const double dist2 = norm2(d), rsum = p.r[i] + p.r[j];
      q.touching = dist2 < rsum * rsum;
      q.k = sphere_pair_kinematics(d, dist2, p.v[i] - p.v[j], p.w[i] * p.r[i] + p.w[j] * p.r[j], p.r[i], p.r[j], p.m[i], p.m[j]);
      const Vec3 dv = p.v[j] - p.v[i];
      q.ndot = (dv - q.k.n * dot(dv, q.k.n)) / std::sqrt(dist2);
    } else {
      double dist = 0;
      s->walls[q.wall].distance(p.x[i], dist, q.k.n);  // a plane at rest: n is fixed
      q.touching = dist < p.r[i];
      q.k.delta = p.r[i] - dist;
      q.k.rstar = p.r[i];
      q.k.mstar = p.m[i];
      const Vec3 vrel = p.v[i] + cross(p.w[i] * p.r[i], q.k.n);
      q.k.vn = dot(vrel, q.k.n);
      q.k.vt = vrel - q.k.n * q.k.vn;
      q.ndot = {};
    }
  }

  // The slot's slip limit and normal force from its last kinematics.
  void limit(ContactSlot& c, double vn_dot) const {
    const HertzMindlin::SlipLimit l = HertzMindlin::slip_limit(prm[c.prm], c.k, vn_dot);
    c.c = l.c;
    c.c_dot = l.c_dot;
    c.fn_raw = l.fn_raw;
    c.fn_scale = l.fn_el + std::abs(l.fn_raw - l.fn_el);
  }

  // d(vn)/dt from the accelerations in D (the rotation terms of vrel have no normal part).
  double vn_dot(const ContactSlot& q, const double* D) const {
    const Vec3 ai = get(D, 3 * n + 3 * q.i);
    if (q.j < 0) return dot(ai, q.k.n);
    const Vec3 aj = get(D, 3 * n + 3 * q.j);
    return dot(ai - aj, q.k.n) + dot(s->p.v[q.i] - s->p.v[q.j], q.ndot);
  }

  void evaluate(double t, const double* Y, double* D) {
    System& S = *s;
    Particles& p = S.p;
    for (std::size_t i = 0; i < n; ++i) {
      p.x[i] = get(Y, 3 * i);
      p.v[i] = get(Y, 3 * n + 3 * i);
      p.w[i] = get(Y, 6 * n + 3 * i);
    }
    S.time = t;
    // Contacts: the history the kernel sees.
    for (std::size_t q = 0; q < cs.size(); ++q) {
      ContactSlot& c = cs[q];
      geometry(c);
      ContactState& st = history(c);
      st = ContactState{};
      c.c = c.c_dot = c.fn_raw = c.fn_scale = 0;
      if (c.bonded || !c.touching) continue;
      limit(c, 0.0);  // c for the hand-off (c' again below, with the accelerations)
      const Vec3 xi = get(Y, off_xi + 3 * q);
      switch (c.mode) {
        case Friction::Stick: st.xi = xi; break;
        case Friction::Slide: st.xi = direction(xi, c.k.vt) * std::max(c.c * (1 + 1e-9), 1e-30); break;
        case Friction::Loose: st.xi = direction(xi, c.k.vt) * 1e-30; break;  // the capped branch, cap 0
        case Friction::Out: break;  // touching before the onset is located: as the explicit code's first step
      }
    }
    // Bonds: the stored vectors in the current bond frame (the kernel's turn is then the identity).
    BondList& b = S.bonds;
    for (std::size_t k = 0; k < bs.size(); ++k) {
      if (b.broken[k]) continue;
      const int i = b.i[k], j = b.j[k];
      bs[k].k = bond_kinematics(p.x[i], p.x[j], p.v[i], p.v[j], p.w[i], p.w[j], b.length0[k]);
      const std::size_t o = off_bond + 10 * k;
      b.normal[k] = bs[k].k.n;
      b.tangential[k] = get(Y, o);
      b.torsion[k] = get(Y, o + 3);
      b.bending[k] = get(Y, o + 6);
      b.plastic_strain[k] = Y[o + 9];
    }
    // dt = 0: the kernels add no history increment, the history is CVODE's.
    contacts->compute(S, 0.0);
    if (bonds) {
      const long before = S.bonds_broken;
      bonds->compute(S, 0.0);
      if (S.bonds_broken != before)
        throw std::runtime_error("reference integrator: a bond broke at t = " + std::to_string(t) +
                                 " s; breakage is outside the reference (raise the fracture strains)");
    }
    ++rhs;
    for (std::size_t i = 0; i < n; ++i) {
      put(D, 3 * i, p.v[i]);
      put(D, 3 * n + 3 * i, p.f[i] * p.inv_m[i]);
      put(D, 6 * n + 3 * i, p.t[i] * p.inv_inertia[i]);
    }
    // Contact history rates.
    for (std::size_t q = 0; q < cs.size(); ++q) {
      ContactSlot& c = cs[q];
      Vec3 rate{};
      if (!c.bonded) c.vn_dot = vn_dot(c, D);
      if (!c.bonded && c.touching) {
        limit(c, c.vn_dot);
        const Vec3 xi = get(Y, off_xi + 3 * q);
        const Vec3 turn = c.k.n * dot(xi, c.ndot);
        if (c.mode == Friction::Stick) {
          rate = c.k.vt - turn;
        } else if (c.mode == Friction::Slide) {
          // On the cap the outward rate is c' (the trial is shortened back to c every step), unless
          // vt grows |xi| more slowly than that, which is sticking (the switch's root is a little later).
          const Vec3 h = direction(xi, c.k.vt);
          const double vr = dot(c.k.vt, h);
          rate = c.k.vt + h * (std::min(vr, c.c_dot) - vr) - turn;
        }
      }
      put(D, off_xi + 3 * q, rate);
    }
    // Bond history rates.
    for (std::size_t k = 0; k < bs.size(); ++k) {
      const std::size_t o = off_bond + 10 * k;
      if (b.broken[k]) {
        for (int m = 0; m < 10; ++m) D[o + m] = 0;
        continue;
      }
      const BondKinematics& kk = bs[k].k;
      const int i = b.i[k], j = b.j[k];
      const BondMaterialData& mat = S.bond_materials[b.material[k]];
      const BondGeometry g = BondGeometry::of(b.diameter[k], b.length0[k]);
      const Vec3 c = p.x[j] - p.x[i], dv = p.v[j] - p.v[i];
      const Vec3 ndot = (dv - kk.n * dot(dv, kk.n)) / norm(c);
      const Vec3 omega = cross(kk.n, ndot) + kk.n * (0.5 * dot(p.w[i] + p.w[j], kk.n));
      bs[k].strain_rate = dot(dv, kk.n) / b.length0[k];
      const Vec3 T = get(Y, o), Q = get(Y, o + 3), B = get(Y, o + 6);
      const BondIncrements rate = elastic_increments(mat, g, kk, 1.0);  // per second: the rates
      Vec3 dT = cross(omega, T) + rate.tangential;
      if (plastic && bs[k].tangential == Friction::Slide) {
        const Vec3 h = direction(T, kk.vt);
        dT -= h * std::max(dot(kk.vt, h), 0.0);  // on the cap: no outward growth
      }
      put(D, o, dT);
      put(D, o + 3, cross(omega, Q) + rate.torsion);
      put(D, o + 6, cross(omega, B) + rate.bending);
      // Plastic flow only outward from the yield surface (until the unloading switch, a little later).
      const double strain_rate = bs[k].strain_rate;
      const Normal nm = bs[k].normal;
      D[o + 9] = nm == Normal::YieldTension ? std::max(strain_rate, 0.0) : (nm == Normal::YieldCompression ? std::min(strain_rate, 0.0) : 0.0);
    }
  }

  // The switch functions: a mode is left when its G falls below zero; S is G's scale. The root
  // functions are G + 2 kTol S (a switch is taken a hair late) and switch_modes takes, at every
  // restart, every switch with G <= kTol S. So after a switch the new mode's root function starts
  // clearly above zero, even at a graze (|xi| touching c while vt . xh = c'), where it would
  // otherwise start at zero and CVODE would not see it leave.
  static constexpr double kTol = 1e-9;
  struct Switch {
    double G = 1, S = 0;
    double root() const { return G + 2 * kTol * S; }
    bool near() const { return G <= kTol * S; }
  };
  Switch contact_switch(const ContactSlot& c, const Vec3& xi) const {
    if (c.mode == Friction::Stick) return {c.c - norm(xi), c.c};
    if (c.mode == Friction::Slide && c.touching) {
      const double vr = dot(c.k.vt, direction(xi, c.k.vt));
      return {vr - c.c_dot, std::abs(vr) + std::abs(c.c_dot)};
    }
    return {};
  }
  double bond_cap(std::size_t k) const {  // |T| at tau_y
    const BondMaterialData& m = s->bond_materials[s->bonds.material[k]];
    return m.tangential_yield * s->bonds.length0[k] / m.shear();
  }
  Switch tangential_switch(std::size_t k, const Vec3& T) const {
    const double cap = bond_cap(k);
    if (!finite(cap)) return {};
    if (bs[k].tangential == Friction::Stick) return {cap - norm(T), cap};
    return {dot(bs[k].k.vt, direction(T, bs[k].k.vt)), norm(bs[k].k.vt)};
  }
  // tension: the switch out of the elastic range towards tension yield (or out of tension yield);
  // otherwise towards compression yield (or out of it).
  Switch normal_switch(std::size_t k, double plastic_strain, bool tension) const {
    const BondMaterialData& m = s->bond_materials[s->bonds.material[k]];
    const double trial = m.young * (bs[k].k.strain - plastic_strain);
    const double sy_t = m.yield_strength, sy_c = m.compression_yield_ratio * m.yield_strength;
    switch (bs[k].normal) {
      case Normal::Elastic:
        if (tension) return finite(sy_t) ? Switch{sy_t - trial, sy_t} : Switch{};
        return finite(sy_c) ? Switch{trial + sy_c, sy_c} : Switch{};
      case Normal::YieldTension: return tension ? Switch{bs[k].strain_rate, rate_scale} : Switch{};
      case Normal::YieldCompression: return tension ? Switch{-bs[k].strain_rate, rate_scale} : Switch{};
    }
    return {};
  }

  // Three root functions per contact slot, then three per bond (each sign change is a switch).
  void roots(const double* Y, double* g) const {
    for (std::size_t q = 0; q < cs.size(); ++q) {
      const ContactSlot& c = cs[q];
      double* gq = g + 3 * q;
      // Onset (up) at delta = +near, end (down) at delta = -near: a restart never sits on a zero.
      const double near = kTol * c.k.rstar;
      gq[0] = c.bonded ? 1.0 : (c.mode == Friction::Out ? c.k.delta - near : c.k.delta + near);
      gq[1] = 1.0;                          // stick -> slide, slide -> stick (down)
      gq[2] = 1.0;                          // Fn through zero: loose (down), loaded again (up)
      if (c.bonded || c.mode == Friction::Out) continue;
      gq[1] = contact_switch(c, get(Y, off_xi + 3 * q)).root();
      // Fn through zero, offset like the other switches (down while loaded, up while loose). Not
      // touching yet (or any more), it keeps its sign: Fn -> 0 as delta -> 0 meets it without a crossing.
      const double off = 2 * kTol * c.fn_scale;
      if (c.mode == Friction::Loose) gq[2] = c.touching ? c.fn_raw - off : -1.0;
      else gq[2] = c.touching ? c.fn_raw + off : 1.0;
    }
    const BondList& b = s->bonds;
    for (std::size_t k = 0; k < bs.size(); ++k) {
      double* gk = g + 3 * cs.size() + 3 * k;
      gk[0] = gk[1] = gk[2] = 1.0;
      if (!plastic || b.broken[k]) continue;
      const std::size_t o = off_bond + 10 * k;
      gk[0] = tangential_switch(k, get(Y, o)).root();
      gk[1] = normal_switch(k, Y[o + 9], true).root();
      gk[2] = normal_switch(k, Y[o + 9], false).root();
    }
  }

  // A contact starts carrying load (onset, or Fn back above zero), with xi = 0. It sticks when its
  // slip limit c is already more than |vt| tau (a damped onset: c ~ delta^-1/4); when c starts at
  // zero it sticks if c grows faster than |xi| would (c' >= |vt|), and slides otherwise.
  void enter(ContactSlot& c, double* xi, ReferenceReport& rep) {
    put(xi, 0, Vec3{});
    // At an onset the root leaves delta at zero or a hair either side: the slip limit is taken as
    // delta -> 0+, at 1e-12 R*.
    ContactKinematics k = c.k;
    k.delta = std::max(k.delta, 1e-12 * k.rstar);
    const HertzMindlin::SlipLimit l = HertzMindlin::slip_limit(prm[c.prm], k, c.vn_dot);
    const double cc = l.c, cd = l.c_dot;
    if (!(l.fn_raw > 0) || prm[c.prm].mu <= 0) {
      c.mode = Friction::Loose;
      return;
    }
    const double vt = norm(c.k.vt);
    if (cc > vt * tau || vt <= cd) {
      c.mode = Friction::Stick;
    } else {
      c.mode = Friction::Slide;
      put(xi, 0, direction(Vec3{}, c.k.vt) * cc);
      ++rep.stick_to_slide;
    }
  }

  // Applies the switches CVODE located (found[r] = +1 rising, -1 falling), and every other switch
  // whose condition holds here to within round-off. Roots closer together than CVODE's smallest
  // step (the symmetric contacts and bonds of a regular granule) are otherwise lost: after the
  // restart, a root function that has already changed sign does not count as crossing.
  void switch_modes(double* Y, const int* found, ReferenceReport& rep) {
    for (std::size_t q = 0; q < cs.size(); ++q) {
      ContactSlot& c = cs[q];
      if (c.bonded) continue;
      const int* f = found + 3 * q;
      double* xi = Y + off_xi + 3 * q;
      const Vec3 h = direction(get(xi, 0), c.k.vt);
      const double vr = dot(c.k.vt, h);
      const double near = kTol * c.k.rstar;
      const Switch sw = contact_switch(c, get(xi, 0));
      // The contact ends: no history. (A falling root of delta while approaching is CVODE meeting
      // delta = 0 again at the onset it just restarted from, not an end.)
      if (c.mode != Friction::Out && ((f[0] < 0 && c.k.vn <= 0) || c.k.delta < -near)) {
        c.mode = Friction::Out;
        put(xi, 0, Vec3{});
        ++rep.contact_ends;
      } else if (c.mode == Friction::Out &&
                 (f[0] > 0 || (c.k.delta > -near && c.k.vn > 0) || (c.touching && c.fn_raw > 0))) {
        ++rep.contact_onsets;
        enter(c, xi, rep);
      } else if (c.mode == Friction::Out || f[0] > 0) {
        continue;  // out, or the onset of a contact this sweep already took in (it was a hair away)
      } else if (c.mode != Friction::Loose && c.touching && c.k.delta > near &&
                 (f[2] < 0 || c.fn_raw <= kTol * c.fn_scale)) {
        c.mode = Friction::Loose;
        put(xi, 0, Vec3{});
        ++rep.loose;
      } else if (c.mode == Friction::Loose && (f[2] > 0 || c.fn_raw > kTol * c.fn_scale)) {
        enter(c, xi, rep);
      } else if (!c.touching || c.k.delta <= near) {
        continue;  // at the onset c and c' are 0/0 (or c ~ delta^-1/4 with damping): enter decided it
      } else if (c.mode == Friction::Stick && (f[1] < 0 || (sw.near() && vr > c.c_dot))) {
        c.mode = Friction::Slide;
        ++rep.stick_to_slide;
      } else if (c.mode == Friction::Slide && (f[1] < 0 || sw.near())) {
        c.mode = Friction::Stick;
        put(xi, 0, h * c.c);  // on the cap exactly
        ++rep.slide_to_stick;
      }
    }
    BondList& b = s->bonds;
    rate_scale = 0;
    for (std::size_t k = 0; k < bs.size(); ++k) rate_scale = std::max(rate_scale, std::abs(bs[k].strain_rate));
    for (std::size_t k = 0; k < bs.size() && plastic; ++k) {
      if (b.broken[k]) continue;
      const int* f = found + 3 * cs.size() + 3 * k;
      const BondMaterialData& mat = s->bond_materials[b.material[k]];
      double* y = Y + off_bond + 10 * k;
      BondSlot& bk = bs[k];
      const Vec3 h = direction(get(y, 0), bk.k.vt);
      const Switch st = tangential_switch(k, get(y, 0));
      if (bk.tangential == Friction::Stick && (f[0] < 0 || (st.near() && dot(bk.k.vt, h) > 0))) {
        bk.tangential = Friction::Slide;
        ++rep.bond_caps;
      } else if (bk.tangential == Friction::Slide && (f[0] < 0 || st.near())) {
        bk.tangential = Friction::Stick;
        put(y, 0, h * bond_cap(k));
        ++rep.bond_cap_releases;
      }
      const Switch nt = normal_switch(k, y[9], true), nc = normal_switch(k, y[9], false);
      const double rate = bk.strain_rate, slow = kTol * rate_scale;
      if (bk.normal == Normal::Elastic && (f[1] < 0 || (nt.near() && rate > slow))) {
        bk.normal = Normal::YieldTension;
        y[9] = bk.k.strain - mat.yield_strength / mat.young;  // on the yield surface exactly
        ++rep.bond_yields;
      } else if (bk.normal == Normal::Elastic && (f[2] < 0 || (nc.near() && rate < -slow))) {
        bk.normal = Normal::YieldCompression;
        y[9] = bk.k.strain + mat.compression_yield_ratio * mat.yield_strength / mat.young;
        ++rep.bond_yields;
      } else if (bk.normal != Normal::Elastic && (f[1] < 0 || nt.near())) {
        bk.normal = Normal::Elastic;
        ++rep.bond_unloads;
      }
    }
  }
};

int rhs_fn(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  static_cast<Problem*>(user)->evaluate(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  return 0;
}

int root_fn(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  Problem& P = *static_cast<Problem*>(user);
  P.evaluate(t, N_VGetArrayPointer(y), P.scratch.data());
  P.roots(N_VGetArrayPointer(y), g);
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + what + " failed (flag " + std::to_string(flag) + ")");
}

// What the reference does not cover, named before it starts.
void check_coverage(const System& s, const ForceKernel& contacts) {
  if (s.clumps.size() > 0) throw std::runtime_error("reference integrator: clumps are not covered");
  if (contacts.name() != "hertz_mindlin+rolling:none")
    throw std::runtime_error("reference integrator: covers the hertz_mindlin law without rolling friction, not " +
                             contacts.name());
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    if (s.wall_contacts[w].particle.empty()) continue;
    const Wall& wall = s.walls[w];
    if (wall.type != Wall::Type::Plane || norm2(wall.velocity) > 0 || !wall.motion.stages.empty())
      throw std::runtime_error("reference integrator: wall '" + wall.name + "' must be a plane at rest");
  }
  for (const BondMaterialData& m : s.bond_materials)
    if (std::isfinite(m.bending_yield) || std::isfinite(m.torsion_yield))
      throw std::runtime_error("reference integrator: bending and torsion yield are not covered (elastic moments only)");
}

}  // namespace

ReferenceReport integrate_reference(System& s, ForceKernel& contacts, BondKernel* bonds, double t_end, double rtol,
                                    const ContactOptions& options) {
  const std::size_t n = s.p.size();
  rebuild_neighbors(s);
  check_coverage(s, contacts);

  Problem P;
  P.s = &s;
  P.contacts = &contacts;
  P.bonds = bonds;
  P.plastic = bonds && bonds->name() == ElasticPlasticBond::kName;
  const int nm = int(s.materials.size());
  P.prm.resize(std::size_t(nm) * nm);
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b)
      P.prm[a * nm + b] = HertzMindlin::make(s.materials[a], s.materials[b], s.interactions.get(a, b), options);
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    ContactSlot c;
    c.i = s.pairs.first[k];
    c.j = s.pairs.second[k];
    c.index = int(k);
    c.prm = s.p.material[c.i] * nm + s.p.material[c.j];
    c.bonded = contact_replaced_by_bond(s, k);
    P.cs.push_back(c);
  }
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    for (std::size_t m = 0; m < s.wall_contacts[w].particle.size(); ++m) {
      ContactSlot c;
      c.i = s.wall_contacts[w].particle[m];
      c.wall = int(w);
      c.index = int(m);
      c.prm = s.p.material[c.i] * nm + s.walls[w].material;
      P.cs.push_back(c);
    }
  P.bs.resize(bonds ? s.bonds.size() : 0);
  P.n = n;
  P.off_xi = 9 * n;
  P.off_bond = P.off_xi + 3 * P.cs.size();
  P.size = P.off_bond + 10 * P.bs.size();
  P.scratch.assign(P.size, 0.0);
  P.tau = 1e-9 * std::max(t_end - s.time, 1e-300);

  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  N_Vector y = N_VNew_Serial(sunindextype(P.size), ctx);
  N_Vector atol = N_VNew_Serial(sunindextype(P.size), ctx);
  double* Y = N_VGetArrayPointer(y);
  double* A = N_VGetArrayPointer(atol);
  // Absolute tolerances scaled to each block: positions and history displacements by the smallest
  // radius (history by 1e-4 of it: it is a small fraction of a radius), velocities by the largest
  // speed (or 1 mm/s), angular velocities by that over the smallest radius, moments by a bond's
  // moment at a milliradian, plastic strains by 1e-3.
  double rmin = 1e300, vmax = 1e-3, mscale = 1e300;
  for (std::size_t i = 0; i < n; ++i) rmin = std::min(rmin, s.p.r[i]), vmax = std::max(vmax, norm(s.p.v[i]));
  for (std::size_t k = 0; k < P.bs.size(); ++k) {
    const BondMaterialData& m = s.bond_materials[s.bonds.material[k]];
    const BondGeometry g = BondGeometry::of(s.bonds.diameter[k], s.bonds.length0[k]);
    mscale = std::min(mscale, 1e-3 * m.young * g.I / g.L0);
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      Y[3 * i + c] = s.p.x[i][c];
      Y[3 * n + 3 * i + c] = s.p.v[i][c];
      Y[6 * n + 3 * i + c] = s.p.w[i][c];
      A[3 * i + c] = rtol * rmin;
      A[3 * n + 3 * i + c] = rtol * vmax;
      A[6 * n + 3 * i + c] = rtol * vmax / rmin;
    }
  for (std::size_t q = 0; q < P.cs.size(); ++q) {
    put(Y, P.off_xi + 3 * q, P.history(P.cs[q]).xi);
    put(A, P.off_xi + 3 * q, Vec3{1, 1, 1} * (rtol * 1e-4 * rmin));
  }
  for (std::size_t k = 0; k < P.bs.size(); ++k) {
    const std::size_t o = P.off_bond + 10 * k;
    put(Y, o, s.bonds.tangential[k]);
    put(Y, o + 3, s.bonds.torsion[k]);
    put(Y, o + 6, s.bonds.bending[k]);
    Y[o + 9] = s.bonds.plastic_strain[k];
    for (int m = 0; m < 9; ++m) A[o + m] = m < 3 ? rtol * 1e-4 * rmin : rtol * mscale;
    A[o + 9] = rtol * 1e-3;
  }
  // The modes at the start: an evaluation gives the kinematics, then each contact and bond is
  // classified as if it had just reached its present state.
  const int nroots = int(3 * (P.cs.size() + P.bs.size()));
  std::vector<int> found(std::size_t(std::max(nroots, 1)), 0);
  ReferenceReport rep;
  P.evaluate(s.time, Y, P.scratch.data());
  P.switch_modes(Y, found.data(), rep);
  rep = ReferenceReport{};  // the start's classification is not a switch

  void* mem = CVodeCreate(CV_ADAMS, ctx);
  SUNNonlinearSolver nls = nullptr;
  auto release = [&] {
    if (mem) CVodeFree(&mem);
    if (nls) SUNNonlinSolFree(nls);
    N_VDestroy(y);
    N_VDestroy(atol);
    SUNContext_Free(&ctx);
  };
  try {
    if (!mem) throw std::runtime_error("CVODE: CVodeCreate failed");
    check(CVodeInit(mem, rhs_fn, s.time, y), "CVodeInit");
    check(CVodeSVtolerances(mem, rtol, atol), "CVodeSVtolerances");
    check(CVodeSetUserData(mem, &P), "CVodeSetUserData");
    check(CVodeSetMaxNumSteps(mem, 10000000), "CVodeSetMaxNumSteps");
    // Non-stiff: Adams with fixed-point iteration, no Jacobian needed.
    nls = SUNNonlinSol_FixedPoint(y, 0, ctx);
    check(CVodeSetNonlinearSolver(mem, nls), "CVodeSetNonlinearSolver");
    if (nroots > 0) check(CVodeRootInit(mem, nroots, root_fn), "CVodeRootInit");
    sunrealtype t = s.time, last_root = -1;
    int repeats = 0;
    while (true) {
      check(CVodeSetStopTime(mem, t_end), "CVodeSetStopTime");
      const int flag = CVode(mem, t_end, y, &t, CV_NORMAL);
      check(flag, "CVode");
      long nst = 0;
      CVodeGetNumSteps(mem, &nst);
      if (flag != CV_ROOT_RETURN || t >= t_end) {
        rep.steps += nst;
        break;
      }
      // A switch: refresh the kinematics at the root, change the modes, restart from here.
      check(CVodeGetRootInfo(mem, found.data()), "CVodeGetRootInfo");
      repeats = t == last_root ? repeats + 1 : 0;
      last_root = t;
      if (repeats > 100) {
        int r = 0;
        while (r < nroots && !found[r]) ++r;
        throw std::runtime_error("reference integrator: root " + std::to_string(r) + " found 100 times at t = " +
                                 std::to_string(t) + " s without progress (a switch that undoes itself)");
      }
      P.evaluate(t, Y, P.scratch.data());
      if (std::getenv("GP_REFERENCE_TRACE")) {
        std::fprintf(stderr, "t = %.9e:", t);
        for (int r = 0; r < nroots; ++r)
          if (found[r]) std::fprintf(stderr, " root %d (%+d)", r, found[r]);
        std::fprintf(stderr, "\n");
      }
      P.switch_modes(Y, found.data(), rep);
      rep.steps += nst;
      check(CVodeReInit(mem, t, y), "CVodeReInit");
    }
    rep.rhs_evaluations = P.rhs;
    // Leave s at the final state with its forces, and the history as the explicit code keeps it.
    P.evaluate(t, Y, P.scratch.data());
    for (std::size_t q = 0; q < P.cs.size(); ++q) {
      const ContactSlot& c = P.cs[q];
      const bool loaded = c.mode == Friction::Stick || c.mode == Friction::Slide;
      P.history(c).xi = loaded && c.touching && !c.bonded ? get(Y, P.off_xi + 3 * q) : Vec3{};
    }
    // The bonds' history as CVODE has it (the kernel's own return mapping wrote its copy over it).
    for (std::size_t k = 0; k < P.bs.size(); ++k) {
      const std::size_t o = P.off_bond + 10 * k;
      s.bonds.tangential[k] = get(Y, o);
      s.bonds.torsion[k] = get(Y, o + 3);
      s.bonds.bending[k] = get(Y, o + 6);
      s.bonds.plastic_strain[k] = Y[o + 9];
    }
    s.time = t;
  } catch (...) {
    release();
    throw;
  }
  release();
  return rep;
}

}  // namespace gp
