// Solid bond models: a beam between two particle centres with normal, tangential, bending and
// torsion stiffness (Potyondy & Cundall 2004).
//   ElasticBond: linear elastic, breaks when sigma = Fn/A + |Mt| d/(2I) >= sigma_c or
//                tau = |Ft|/A + |Mn| d/(2J) >= tau_c.
//   ElasticPlasticBond: the porcelain paper's bond (MUSEN "elastic perfectly plastic"): return
//                mapping in the normal direction (plastic strain per bond, unloading along E),
//                compression yield = ratio * tension yield, tangential stress capped at tau_y,
//                bending and torsion moments capped where their outer-fibre stress reaches
//                sigma_b (|Mb| d/(2I)) and tau_t (|Mt| d/(2J)), elastic without limit by default
//                as in the paper; breaks by strain (tension: epsilon > eps_f, and optionally
//                compression).
// Neither has viscous damping.
// Stored vectors are already rotated with the bond when these functions are called.
#pragma once
#include <cmath>

#include "models/BondKinematics.hpp"
#include "models/BondMaterial.hpp"

namespace gp {

struct BondState {
  Vec3& tangential;  // tangential displacement of i relative to j [m]
  Vec3& torsion;     // torsion moment on i [N m]
  Vec3& bending;     // bending moment on i [N m]
  double& plastic_strain;
};

struct BondResult {
  Vec3 force_i;   // force on i (on j: the opposite) [N]
  Vec3 torque_i;  // [N m]
  Vec3 torque_j;  // [N m]
  bool broken = false;
  bool yielded = false;
};

// The elastic change of a bond's stored vectors over dt, in the bond frame: the tangential
// displacement grows with the tangential velocity, the torsion and bending moments with the
// relative spin (G J / L0 and E I / L0). With dt = 1 s these are the rates the CVODE reference
// integrates (core/engine/ReferenceIntegrator.cpp), so both paths use this one function.
struct BondIncrements {
  Vec3 tangential, torsion, bending;
};
inline BondIncrements elastic_increments(const BondMaterialData& p, const BondGeometry& g, const BondKinematics& k, double dt) {
  const double G = p.shear();
  return {k.vt * dt, k.wn * -(dt * G * g.J * g.inv_L0), k.wt * -(dt * p.young * g.I * g.inv_L0)};
}

namespace bond_detail {
// Elastic tangential, torsion and bending updates shared by both models; returns the tangential force on i.
inline Vec3 shear_and_moments(const BondMaterialData& p, const BondGeometry& g, const BondKinematics& k, BondState& s, double dt) {
  const BondIncrements d = elastic_increments(p, g, k, dt);
  s.tangential += d.tangential;
  s.torsion += d.torsion;
  s.bending += d.bending;
  return s.tangential * (-p.shear() * g.A * g.inv_L0);
}
inline void finish(BondResult& r, const BondKinematics& k, const Vec3& fn, const Vec3& ft, const BondState& s) {
  r.force_i = fn + ft;
  const Vec3 lever = cross(k.half_c, ft);  // moment of Ft about the bond centre, same on both particles
  r.torque_i = s.torsion + s.bending + lever;
  r.torque_j = -s.torsion - s.bending + lever;
}
}  // namespace bond_detail

struct ElasticBond {
  static constexpr const char* kName = "elastic";
  static inline BondResult update(const BondMaterialData& p, const BondGeometry& g, const BondKinematics& k, BondState s, double dt) {
    BondResult r;
    const double sigma_n = p.young * k.strain;  // tension > 0
    const Vec3 fn = k.n * (sigma_n * g.A);      // tension pulls i towards j
    const Vec3 ft = bond_detail::shear_and_moments(p, g, k, s, dt);
    const double sigma = sigma_n + norm(s.bending) * g.d / (2 * g.I);
    const double tau = norm(ft) / g.A + norm(s.torsion) * g.d / (2 * g.J);
    r.broken = (sigma >= p.normal_strength) | (tau >= p.shear_strength);
    bond_detail::finish(r, k, fn, ft, s);
    return r;
  }
};

struct ElasticPlasticBond {
  static constexpr const char* kName = "elastic_plastic";
  // Shortens a stored moment to |M| <= cap (a select, no branch); returns whether it did.
  static inline bool cap_moment(Vec3& M, double cap) {
    const double m = norm(M);
    const bool over = m > cap;
    M *= over ? cap / m : 1.0;
    return over;
  }
  static inline BondResult update(const BondMaterialData& p, const BondGeometry& g, const BondKinematics& k, BondState s, double dt) {
    BondResult r;
    // Normal: elastic trial stress, then return to the yield surface (perfect plasticity). Written
    // without branches (selects), so that the bond batch's loop vectorises.
    const double sy_t = p.yield_strength, sy_c = p.compression_yield_ratio * p.yield_strength;
    const double trial = p.young * (k.strain - s.plastic_strain), inv_E = 1 / p.young;
    const bool yield_t = trial > sy_t, yield_c = trial < -sy_c;
    s.plastic_strain = yield_t ? k.strain - sy_t * inv_E : (yield_c ? k.strain + sy_c * inv_E : s.plastic_strain);
    const double sigma = yield_t ? sy_t : (yield_c ? -sy_c : trial);
    const Vec3 fn = k.n * (sigma * g.A);
    Vec3 ft = bond_detail::shear_and_moments(p, g, k, s, dt);
    // Tangential: the stress |Ft|/A is capped at tau_y by shortening the stored displacement.
    const double ft_abs = norm(ft), cap = p.tangential_yield * g.A;
    const bool capped = ft_abs > cap;
    const double scale = capped ? cap / ft_abs : 1.0;  // x 1 leaves the bits as they are
    ft *= scale;
    s.tangential *= scale;
    // Bending and torsion: perfectly plastic moments, capped where the outer fibre (at d/2) reaches
    // its yield stress, the same return as the tangential one. An infinite yield gives an infinite
    // cap, which nothing exceeds: the elastic moments of the paper's bond.
    const bool bent = cap_moment(s.bending, p.bending_yield * g.W);        // 2 I / d
    const bool twisted = cap_moment(s.torsion, p.torsion_yield * 2 * g.W);  // 2 J / d
    r.yielded = yield_t | yield_c | capped | bent | twisted;
    r.broken = (k.strain > p.fracture_strain_tension) | (k.strain < -p.fracture_strain_compression);
    bond_detail::finish(r, k, fn, ft, s);
    return r;
  }
};

}  // namespace gp
