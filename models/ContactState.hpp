// ContactState: the history a contact carries between steps (fixed size, no heap).
#pragma once
#include <numbers>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/math/Vec3.hpp"

namespace gp {

struct ContactState {
  Vec3 xi;  // accumulated tangential displacement of i relative to j [m]
  Vec3 mr;  // accumulated rolling moment on i (elastic-plastic rolling only) [N m]
  double dmax = 0;  // largest overlap so far (elastic-plastic normal law only) [m]
};

// Whether a state holds any history (a bit set in any of its numbers; -0.0 counts): one test of
// the ORed bits instead of seven floating-point comparisons, for the pair loop's separated pairs.
inline bool has_history(const ContactState& s) {
  static_assert(sizeof(ContactState) == 7 * sizeof(double), "ContactState is seven doubles");
  std::uint64_t w[7];
  std::memcpy(w, &s, sizeof w);
  return (w[0] | w[1] | w[2] | w[3] | w[4] | w[5] | w[6]) != 0;
}

// What a contact law needs to know about one contact at one step.
// n points from i to the other body (particle j or the wall); vrel is the velocity of i's contact
// point relative to the other body's contact point.
struct ContactKinematics {
  Vec3 n;
  double delta;  // overlap [m], > 0 in contact
  double rstar;  // effective radius [m]
  double mstar;  // effective mass [kg]
  double vn;     // dot(vrel, n), > 0 while approaching [m/s]
  Vec3 vt;       // tangential part of vrel [m/s]
};

// The kinematics of a contact between spheres i and j, from d = x_j - x_i (dist2 = |d|^2, below
// (r_i + r_j)^2), the centres' relative velocity dv = v_i - v_j and the lever sum
// ws = w_i r_i + w_j r_j (the contact point's velocity relative to j's is dv + ws x n). Written
// once: the force kernel's batches (a vectorised loop over a batch's lanes) and the CVODE
// reference both call it.
inline ContactKinematics sphere_pair_kinematics(const Vec3& d, double dist2, const Vec3& dv, const Vec3& ws, double ri, double rj,
                                                double mi, double mj) {
  const double rsum = ri + rj;
  const double dist = std::sqrt(dist2);
  ContactKinematics c;
  c.n = d * (1.0 / dist);
  c.delta = rsum - dist;
  c.rstar = ri * rj / rsum;
  c.mstar = mi * mj / (mi + mj);
  const Vec3 vrel = dv + cross(ws, c.n);
  c.vn = dot(vrel, c.n);
  c.vt = vrel - c.n * c.vn;
  return c;
}

// What a normal+tangential law returns: force on i is -fn n + ft.
struct ContactForce {
  double fn;     // total normal force, > 0 repulsive [N]
  double fn_el;  // elastic part [N]
  double kt;     // current tangential stiffness [N/m] (rolling spring uses it)
  Vec3 ft;       // tangential force on i [N]
};

// Damping ratio from restitution: beta = ln e / sqrt(ln^2 e + pi^2) (negative for e < 1).
inline double beta_from_restitution(double e) {
  constexpr double kPi = std::numbers::pi;
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + kPi * kPi);
}

// Rotates the stored tangential vector onto the current tangent plane, keeping its length
// (models/README.md, Hertz-Mindlin: the history is turned onto the current tangent plane).
inline void project_to_tangent_plane(Vec3& xi, const Vec3& n) {
  const double dn = dot(xi, n);
  const double len2 = norm2(xi);
  const double dn2 = dn * dn;
  xi -= n * dn;
  // Restore the length; skipped when the plane turned so little that the correction is below 1e-12
  // (a sticking contact turns by far less than a microradian per step).
  if (dn2 > 1e-12 * len2 && len2 > dn2) xi *= std::sqrt(len2 / (len2 - dn2));
}

}  // namespace gp
