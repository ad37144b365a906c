// ContactBatch: the pair loop's contacts gathered into fixed-size structure-of-arrays batches, so
// that the contact's kinematics and the contact law run as vectorised loops over many contacts,
// then the forces are scattered to the particles in pair order (deterministic). The gather stores
// only what it loaded (centre offset, velocities, radii, masses); the square root and divisions of
// the kinematics (sphere_pair_kinematics) and the law (the model's own inline force function) run
// over the lanes. A pair-to-wall contact computes its kinematics itself and calls the law directly.
#pragma once
#include "core/math/Vec3.hpp"
#include "models/ContactState.hpp"

namespace gp {

template <class Elastic>
struct ContactBatch {
  using Params = typename Elastic::Params;
  static constexpr int kSize = 256;
  int n = 0;
  // gathered: d = x_j - x_i and its square, dv = v_i - v_j, ws = w_i r_i + w_j r_j, radii and masses
  alignas(64) double dx[kSize], dy[kSize], dz[kSize], dist2[kSize], dvx[kSize], dvy[kSize], dvz[kSize];
  alignas(64) double wsx[kSize], wsy[kSize], wsz[kSize], ra[kSize], rb[kSize], ma[kSize], mb[kSize];
  // the law's inputs (kinematics from the gathered values)
  alignas(64) int pair[kSize], pi[kSize], pj[kSize], prm[kSize];
  alignas(64) double nx[kSize], ny[kSize], nz[kSize], delta[kSize], rstar[kSize], mstar[kSize], vn[kSize];
  alignas(64) double vtx[kSize], vty[kSize], vtz[kSize], xix[kSize], xiy[kSize], xiz[kSize];
  alignas(64) double dmax[kSize];  // the elastic-plastic law's history (unused by the elastic laws)
  // outputs (xi is updated in place)
  alignas(64) double fn[kSize], fn_el[kSize], kt[kSize], ftx[kSize], fty[kSize], ftz[kSize];

  static constexpr bool kPlastic = requires { Elastic::kPlastic; };

  inline void push(int k, int i, int j, int param, const Vec3& d, double d2, const Vec3& dv, const Vec3& ws, double ri, double rj,
                   double mi, double mj, const Vec3& xi, double dm = 0) {
    pair[n] = k; pi[n] = i; pj[n] = j; prm[n] = param;
    dx[n] = d.x; dy[n] = d.y; dz[n] = d.z; dist2[n] = d2;
    dvx[n] = dv.x; dvy[n] = dv.y; dvz[n] = dv.z;
    wsx[n] = ws.x; wsy[n] = ws.y; wsz[n] = ws.z;
    ra[n] = ri; rb[n] = rj; ma[n] = mi; mb[n] = mj;
    xix[n] = xi.x; xiy[n] = xi.y; xiz[n] = xi.z;
    if constexpr (kPlastic) dmax[n] = dm;
    ++n;
  }

  // The lanes' kinematics from what was gathered (one vectorised loop).
  inline void kinematics_all() {
    const double *__restrict gx = dx, *__restrict gy = dy, *__restrict gz = dz, *__restrict g2 = dist2, *__restrict ux = dvx,
                 *__restrict uy = dvy, *__restrict uz = dvz, *__restrict sx = wsx, *__restrict sy = wsy, *__restrict sz = wsz,
                 *__restrict r1 = ra, *__restrict r2 = rb, *__restrict m1 = ma, *__restrict m2 = mb;
    double *__restrict onx = nx, *__restrict ony = ny, *__restrict onz = nz, *__restrict od = delta, *__restrict ors = rstar,
           *__restrict oms = mstar, *__restrict ovn = vn, *__restrict otx = vtx, *__restrict oty = vty, *__restrict otz = vtz;
    const int count = n;
#pragma GCC ivdep
    for (int l = 0; l < count; ++l) {
      const ContactKinematics c =
          sphere_pair_kinematics({gx[l], gy[l], gz[l]}, g2[l], {ux[l], uy[l], uz[l]}, {sx[l], sy[l], sz[l]}, r1[l], r2[l], m1[l], m2[l]);
      onx[l] = c.n.x; ony[l] = c.n.y; onz[l] = c.n.z;
      od[l] = c.delta; ors[l] = c.rstar; oms[l] = c.mstar; ovn[l] = c.vn;
      otx[l] = c.vt.x; oty[l] = c.vt.y; otz[l] = c.vt.z;
    }
  }

  inline ContactKinematics kinematics(int l) const {
    return ContactKinematics{{nx[l], ny[l], nz[l]}, delta[l], rstar[l], mstar[l], vn[l], {vtx[l], vty[l], vtz[l]}};
  }

  // The contact law over all lanes (restrict pointers: the lanes' arrays do not alias).
  inline void evaluate(const Params* __restrict params, double dt) {
    kinematics_all();
    const int* __restrict pr = prm;
    const double *__restrict anx = nx, *__restrict any = ny, *__restrict anz = nz, *__restrict ad = delta,
                 *__restrict ars = rstar, *__restrict ams = mstar, *__restrict avn = vn, *__restrict atx = vtx,
                 *__restrict aty = vty, *__restrict atz = vtz;
    double *__restrict axx = xix, *__restrict axy = xiy, *__restrict axz = xiz, *__restrict ofn = fn,
           *__restrict ofe = fn_el, *__restrict okt = kt, *__restrict ofx = ftx, *__restrict ofy = fty,
           *__restrict ofz = ftz;
    const int count = n;
#pragma GCC ivdep
    for (int l = 0; l < count; ++l) {
      const ContactKinematics c{{anx[l], any[l], anz[l]}, ad[l], ars[l], ams[l], avn[l], {atx[l], aty[l], atz[l]}};
      Vec3 xi{axx[l], axy[l], axz[l]};
      ContactForce out;
      if constexpr (kPlastic) out = Elastic::force(params[pr[l]], c, xi, dmax[l], dt);
      else out = Elastic::force(params[pr[l]], c, xi, dt);
      ofn[l] = out.fn; ofe[l] = out.fn_el; okt[l] = out.kt;
      ofx[l] = out.ft.x; ofy[l] = out.ft.y; ofz[l] = out.ft.z;
      axx[l] = xi.x; axy[l] = xi.y; axz[l] = xi.z;
    }
  }
};

}  // namespace gp
