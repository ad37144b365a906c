// LinearSpringDashpot: the PFC linear contact of the biomass (Przywara et al. 2024), wheat (Sarnavi et al. 2013) and
// 2D silo (the DEM-tool paper) papers; see models/README.md.
//   Fn = kn delta + cn vn, cn = -2 beta sqrt(kn m*);  dFt = -ks vt dt;  |Ft| <= mu Fn
// No tangential damping (as in PFC's linear model), so the cap on the spring is the cap on the whole
// tangential force.
#pragma once
#include <numbers>
#include <algorithm>
#include <cmath>

#include "models/ContactState.hpp"
#include "models/Material.hpp"

namespace gp {

struct LinearSpringDashpot {
  static constexpr const char* kName = "linear";
  static constexpr double kTangentOverSecant = 1.0;  // dFn_el/d(delta) = kn = Fn_el / delta
  static constexpr bool kSpringConstants = true;      // its interactions give kn_N_m and ks_N_m
  struct Params {
    double kn = 0, ks = 0;  // [N/m]
    double damp = 0;        // -2 beta >= 0
    double mu = 0, mur = 0;
    double fn_floor = -1e300;  // 0 clips Fn >= 0
  };

  static Params make(const Material&, const Material&, const Interaction& ia, const ContactOptions& o) {
    Params p;
    p.kn = ia.kn;
    p.ks = ia.ks;
    p.damp = -2.0 * beta_from_restitution(ia.restitution);
    p.mu = ia.sliding_friction;
    p.mur = ia.rolling_friction;
    p.fn_floor = o.clip_attractive ? 0.0 : -1e300;
    return p;
  }

  static inline ContactForce force(const Params& p, const ContactKinematics& k, Vec3& xi, double dt) {
    ContactForce out;
    out.fn_el = p.kn * k.delta;
    out.fn = out.fn_el + p.damp * std::sqrt(p.kn * k.mstar) * k.vn;
    out.fn = out.fn > p.fn_floor ? out.fn : p.fn_floor;  // by value: vectorizes (std::max returns a reference)
    out.kt = p.ks;
    project_to_tangent_plane(xi, k.n);
    xi += k.vt * dt;
    out.ft = xi * (-p.ks);
    const double cap = p.mu * (out.fn > 0 ? out.fn : 0.0);  // an attractive (damping) normal force carries no friction
    const double ft2 = norm2(out.ft);
    if (ft2 > cap * cap) {
      out.ft *= cap / std::sqrt(ft2);
      xi = p.ks > 0 ? out.ft * (-1.0 / p.ks) : Vec3{};
    }
    return out;
  }

  static double normal_energy(const Params& p, double, double delta) { return 0.5 * p.kn * delta * delta; }
  // Half period of the undamped spring: pi sqrt(m*/kn).
  static double contact_time(const Params& p, double, double mstar, double) {
    return std::numbers::pi * std::sqrt(mstar / p.kn);
  }
};

}  // namespace gp
