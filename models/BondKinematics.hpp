// BondKinematics: what a beam bond between particle centres i and j sees in one step
// (Potyondy & Cundall 2004), and the rotation of its stored vectors with the bond so
// that a rigid rotation of the pair produces no force (objectivity).
#pragma once
#include <numbers>
#include <cmath>

#include "core/math/Vec3.hpp"

namespace gp {

constexpr double kBondPi = std::numbers::pi;

struct BondGeometry {
  double d, A, I, J, L0;  // diameter, area pi d^2/4, I = pi d^4/64, J = 2 I, initial length
  double inv_L0;          // 1 / L0 (the stiffnesses E A/L0, G A/L0, G J/L0, E I/L0 multiply by it)
  double W;               // section modulus 2 I / d = pi d^3/32: the outer fibre's bending stress is |Mb| / W
  static BondGeometry of(double d, double L0) {
    const double A = kBondPi * d * d / 4, I = kBondPi * d * d * d * d / 64;
    return {d, A, I, 2 * I, L0, 1 / L0, kBondPi * d * d * d / 32};
  }
};

struct BondKinematics {
  Vec3 n;         // unit vector from i to j
  Vec3 half_c;    // (x_j - x_i) / 2: lever from i to the bond centre
  double strain;  // (L - L0) / L0
  Vec3 vt;        // tangential velocity of i's material at the bond centre relative to j's
  Vec3 wn, wt;    // relative rotation rate w_i - w_j: twisting (along n) and bending parts
};

// The same from the relative quantities a batch gathers: c = x_j - x_i, dv = v_i - v_j, ws = w_i + w_j,
// wr = w_i - w_j (each computed as bond_kinematics does, so both give the same bits).
inline BondKinematics bond_kinematics_rel(const Vec3& c, const Vec3& dv, const Vec3& ws, const Vec3& wr, double L0) {
  BondKinematics k;
  const double L = norm(c);
  k.n = c * (1 / L);
  k.half_c = c * 0.5;
  k.strain = (L - L0) / L0;
  // v_i + w_i x (c/2) - (v_j + w_j x (-c/2))
  const Vec3 vrel = dv + cross(ws, k.half_c);
  k.vt = vrel - k.n * dot(vrel, k.n);
  k.wn = k.n * dot(wr, k.n);
  k.wt = wr - k.wn;
  return k;
}

// The bond's turn about its own axis n in one step: the mean of the two particles' spins along it,
// from ws = w_i + w_j (models/README.md, Objectivity). Written once for the batch's lanes, the scalar
// path and the batch's test of which ranges need the scalar path.
inline double bond_spin_angle(const Vec3& ws, const Vec3& n, double dt) { return 0.5 * dot(ws, n) * dt; }

inline BondKinematics bond_kinematics(const Vec3& xi, const Vec3& xj, const Vec3& vi, const Vec3& vj, const Vec3& wi,
                                      const Vec3& wj, double L0) {
  return bond_kinematics_rel(xj - xi, vi - vj, wi + wj, wi - wj, L0);
}

// A 3x3 rotation (the generators turn granule templates with it; the bond test's oracle builds the
// bond's turn and spin as one).
struct Rotation {
  double m[3][3];
  Vec3 operator()(const Vec3& v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  // Rotation about unit axis k by the angle with cosine c and sine s (Rodrigues).
  static Rotation about(const Vec3& k, double c, double s) {
    const double t = 1 - c;
    return {{{c + t * k.x * k.x, t * k.x * k.y - s * k.z, t * k.x * k.z + s * k.y},
             {t * k.y * k.x + s * k.z, c + t * k.y * k.y, t * k.y * k.z - s * k.x},
             {t * k.z * k.x - s * k.y, t * k.z * k.y + s * k.x, c + t * k.z * k.z}}};
  }
  Rotation then(const Rotation& b) const {  // b after this
    Rotation r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i][j] = b.m[i][0] * m[0][j] + b.m[i][1] * m[1][j] + b.m[i][2] * m[2][j];
    return r;
  }
};

// The spin per step is tiny (|w dt| ~ 1e-6 rad): a Taylor series to t^6 / t^7 is exact to round-off
// below 1e-2 rad (truncation < t^8/40320 = 2.5e-21) and skips the libm call, 7 % of a paper-scale step.
constexpr double kSpinTaylorLimit = 1e-2;
inline void spin_cos_sin_taylor(double t, double& cs, double& sn) {
  const double t2 = t * t;
  cs = 1 - t2 * (1.0 / 2 - t2 * (1.0 / 24 - t2 * (1.0 / 720)));
  sn = t * (1 - t2 * (1.0 / 6 - t2 * (1.0 / 120 - t2 * (1.0 / 5040))));
}

// cos and sin of a bond's spin in one step: the Taylor series below the limit (every lane of the
// vectorised batch), libm above it (the scalar path only).
inline void spin_cos_sin(double t, double& cs, double& sn) {
  if (std::abs(t) < kSpinTaylorLimit) {
    spin_cos_sin_taylor(t, cs, sn);
  } else {
    cs = std::cos(t);
    sn = std::sin(t);
  }
}

// A bond's stored shear, torsion and bending vectors carried from its old axis a onto its new axis n
// (both unit): the smallest rotation R from a to n, then the spin about n by the angle with cosine cs
// and sine sn, and put back exactly in (shear, bending) or along (torsion) the new frame. One
// definition for the scalar kernel and the batch's lanes.
//  - Rodrigues' formula with the unnormalised axis u = a x n, c = a . n:
//    R v = c v + u x v + u (u . v) / (1 + c), which needs no square root and stays finite as n -> a
//    (R = identity there; |u|^2 / (1 + c) = 1 - c stays below 2 as n -> -a).
//  - Because R a = n, n . (R v) = a . v: the torsion becomes n (a . v), and the part of R v normal to
//    the bond is R v - n (a . v), which the spin about n keeps normal to it.
// Called only once a has been set (the first step keeps the vectors as they are).
inline void carry_bond_vectors(const Vec3& a, const Vec3& n, double cs, double sn, Vec3& tang, Vec3& tors, Vec3& bend) {
  const Vec3 u = cross(a, n);
  // A bond flipped end over end in one step (only when two particles pass through each other): the
  // turn's axis is undefined; f = 0 turns the normal vectors by half a turn about a (R v = -v).
  const double c = dot(a, n), f = 1 + c > 1e-12 ? 1 / (1 + c) : 0.0;
  const auto turn_normal = [&](const Vec3& v) {
    const Vec3 r = v * c + cross(u, v) + u * (dot(u, v) * f) - n * dot(a, v);
    return r * cs + cross(n, r) * sn;
  };
  tang = turn_normal(tang);
  bend = turn_normal(bend);
  tors = n * dot(a, tors);
}

// Rotates v about unit axis n by angle t.
inline Vec3 rotate_about(const Vec3& v, const Vec3& n, double t) {
  const double c = std::cos(t), s = std::sin(t);
  return v * c + cross(n, v) * s + n * (dot(n, v) * (1 - c));
}

}  // namespace gp
