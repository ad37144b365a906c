// Rolling resistance, optional part of a contact law. Absent rolling is an empty type: no code runs.
//  - NoRolling
//  - ConstantTorqueRolling (EDEM standard / MUSEN): M_i = -mu_r |Fn_el| R_i w_i/|w_i|
//  - ElasticPlasticRolling (Ai et al. 2011, LIGGGHTS epsd2): spring kr = kt R*^2 on the relative
//    rolling rotation, moment capped at mu_r R* |Fn|. Better behaved in quasi-static packings.
#pragma once
#include <cmath>

#include "models/ContactState.hpp"

namespace gp {

struct NoRolling {
  static constexpr const char* kName = "none";
  static constexpr bool kActive = false;
  template <class P>
  static inline void torque(const P&, const ContactKinematics&, const ContactForce&, ContactState&, const Vec3&,
                            const Vec3&, double, double, double, Vec3&, Vec3&) {}
};

struct ConstantTorqueRolling {
  static constexpr const char* kName = "constant_torque";
  static constexpr bool kActive = true;
  // wi, wj: angular velocities; ri, rj: radii (rj = 0 for a wall); adds to ti, tj.
  template <class P>
  static inline void torque(const P& p, const ContactKinematics&, const ContactForce& cf, ContactState&,
                            const Vec3& wi, const Vec3& wj, double ri, double rj, double, Vec3& ti, Vec3& tj) {
    const double m = p.mur * std::fabs(cf.fn_el);
    const double wi2 = norm2(wi), wj2 = norm2(wj);
    if (wi2 > 0) ti -= wi * (m * ri / std::sqrt(wi2));
    if (wj2 > 0 && rj > 0) tj -= wj * (m * rj / std::sqrt(wj2));
  }
};

struct ElasticPlasticRolling {
  static constexpr const char* kName = "elastic_plastic";
  static constexpr bool kActive = true;
  template <class P>
  static inline void torque(const P& p, const ContactKinematics& k, const ContactForce& cf, ContactState& s,
                            const Vec3& wi, const Vec3& wj, double, double, double dt, Vec3& ti, Vec3& tj) {
    Vec3 wr = wi - wj;
    wr -= k.n * dot(wr, k.n);  // rolling part only (twisting is not resisted)
    project_to_tangent_plane(s.mr, k.n);
    const double kr = cf.kt * k.rstar * k.rstar;
    s.mr -= wr * (kr * dt);
    const double cap = p.mur * k.rstar * std::fabs(cf.fn);
    const double m2 = norm2(s.mr);
    if (m2 > cap * cap) s.mr *= cap / std::sqrt(m2);
    ti += s.mr;
    tj -= s.mr;
  }
};

}  // namespace gp
