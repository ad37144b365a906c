// BondBatch: the bond update of a contiguous range of bonds as three short vectorised loops, the
// bonds' own state read and written where it lies in the BondList (nothing copied into a batch and
// out again):
//  1. the pairs' motion, gathered through the bonds' indices, and the kinematics, kept in the
//     batch's structure of arrays (in L1);
//  2. the stored vectors carried onto the new bond axis;
//  3. the bond model, the new state in place, the forces and torques on the two ends.
// In one long loop too many values were live at once and GCC spilled most of them to the stack.
// Each lane does what the scalar update does (BondKernel's update_scalar), the
// same operations in the same order (equal to round-off: the compiler may fuse multiply-adds
// differently in vector code).
//  - A bond broken before this step carries nothing (its force is zero) and keeps its state: a
//    bitwise blend, which the optimiser cannot turn into the conditional store that would end the
//    vectorisation.
//  - The caller must not pass a range holding a lane whose spin in one step reaches 1e-2 rad
//    (has_fast_spin): it needs cos and sin (no vector form here), and the scalar path does it.
#pragma once
#include <bit>
#include <cmath>
#include <cstdint>

#include "core/engine/Bonds.hpp"
#include "core/engine/Particles.hpp"
#include "core/math/Vec3.hpp"
#include "models/BondKinematics.hpp"
#include "models/BondMaterial.hpp"
#include "models/ElasticPlasticBond.hpp"

namespace gp {

// Component-wise choice (a select per component: no branch in a vector loop).
inline Vec3 select(bool c, const Vec3& a, const Vec3& b) { return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z}; }

// A lane's material copied field by field: GCC (12) vectorises these gathers, not the ones through
// a reference into the materials array.
inline BondMaterialData lane_material(const BondMaterialData& m) {
  BondMaterialData p;
  p.young = m.young;
  p.poisson = m.poisson;
  p.normal_strength = m.normal_strength;
  p.shear_strength = m.shear_strength;
  p.yield_strength = m.yield_strength;
  p.compression_yield_ratio = m.compression_yield_ratio;
  p.tangential_yield = m.tangential_yield;
  p.bending_yield = m.bending_yield;
  p.torsion_yield = m.torsion_yield;
  p.fracture_strain_tension = m.fracture_strain_tension;
  p.fracture_strain_compression = m.fracture_strain_compression;
  return p;
}

// Bitwise choice between two doubles under an all-ones or all-zeros mask: a select the optimiser
// does not turn back into a conditional store (which would end the loop's vectorisation).
inline double blend(std::uint64_t keep, double a, double b) {
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & keep) | (std::bit_cast<std::uint64_t>(b) & ~keep));
}
inline Vec3 blend(std::uint64_t keep, const Vec3& a, const Vec3& b) {
  return {blend(keep, a.x, b.x), blend(keep, a.y, b.y), blend(keep, a.z, b.z)};
}

// A Vec3 stored component by component (GCC 12 does not vectorise the aggregate copy).
inline void put(Vec3& to, const Vec3& v) { to.x = v.x; to.y = v.y; to.z = v.z; }

struct BondBatch {
  static constexpr int kSize = 128;  // bonds per range: 35 arrays of 128 doubles, 35 KB, within L1

  // Whether a bond of [k0, k1) spins by kSpinTaylorLimit or more in one step about its axis (the
  // test the lanes would make: half the summed spin along the current bond direction).
  static inline bool has_fast_spin(const BondList& bl, const Particles& p, double dt, int k0, int k1) {
    for (int k = k0; k < k1; ++k) {
      const int i = bl.i[k], j = bl.j[k];
      const Vec3 c = p.x[j] - p.x[i];
      if (std::abs(bond_spin_angle(p.w[i] + p.w[j], c * (1 / norm(c)), dt)) >= kSpinTaylorLimit) return true;
    }
    return false;
  }

  // The kinematics of one range, structure of arrays (pass 1 writes them, pass 2 reads them): two
  // short loops keep far fewer values live than one long one.
  alignas(64) double nx[kSize], ny[kSize], nz[kSize], hx[kSize], hy[kSize], hz[kSize], strain[kSize];
  alignas(64) double vtx[kSize], vty[kSize], vtz[kSize], wnx[kSize], wny[kSize], wnz[kSize];
  alignas(64) double wtx[kSize], wty[kSize], wtz[kSize], spin[kSize];
  // the stored vectors carried onto the new axis (pass 2 writes them, pass 3 reads them)
  alignas(64) double tx[kSize], ty[kSize], tz[kSize], qx[kSize], qy[kSize], qz[kSize], bx[kSize], by[kSize], bz[kSize];
  // the results: force on the first particle (on the second: the opposite), torques on both (zero for
  // a broken bond), which the kernel adds onto the particles
  alignas(64) double fx[kSize], fy[kSize], fz[kSize], tix[kSize], tiy[kSize], tiz[kSize];
  alignas(64) double tjx[kSize], tjy[kSize], tjz[kSize];

  // Updates bonds [k0, k1) in place; returns how many broke in this step.
  // kOneMaterial: every bond has material 0 (most scenes), read once instead of gathered per lane.
  template <class Model, bool kOneMaterial>
  [[gnu::flatten]] inline int evaluate(BondList& bl, const Particles& p, const BondMaterialData* __restrict materials,
                                       double dt, int k0, int k1) {
    const int n = k1 - k0;
    const int *__restrict bi = bl.i.data() + k0, *__restrict bj = bl.j.data() + k0, *__restrict bm = bl.material.data() + k0;
    const Vec3 *__restrict x = p.x.data(), *__restrict v = p.v.data(), *__restrict w = p.w.data();
    const double *__restrict diam = bl.diameter.data() + k0, *__restrict len0 = bl.length0.data() + k0;
    Vec3 *__restrict nrm = bl.normal.data() + k0, *__restrict tan_ = bl.tangential.data() + k0,
         *__restrict tor = bl.torsion.data() + k0, *__restrict ben = bl.bending.data() + k0;
    double* __restrict pls = bl.plastic_strain.data() + k0;
    unsigned char *__restrict brk = bl.broken.data() + k0, *__restrict yld = bl.yielded.data() + k0;
    double *__restrict nx_ = nx, *__restrict ny_ = ny, *__restrict nz_ = nz, *__restrict hx_ = hx, *__restrict hy_ = hy,
           *__restrict hz_ = hz, *__restrict st_ = strain, *__restrict vtx_ = vtx, *__restrict vty_ = vty,
           *__restrict vtz_ = vtz, *__restrict wnx_ = wnx, *__restrict wny_ = wny, *__restrict wnz_ = wnz,
           *__restrict wtx_ = wtx, *__restrict wty_ = wty, *__restrict wtz_ = wtz, *__restrict sp_ = spin, *__restrict tx_ = tx,
           *__restrict ty_ = ty, *__restrict tz_ = tz, *__restrict qx_ = qx, *__restrict qy_ = qy, *__restrict qz_ = qz,
           *__restrict bx_ = bx, *__restrict by_ = by, *__restrict bz_ = bz, *__restrict fx_ = fx, *__restrict fy_ = fy,
           *__restrict fz_ = fz, *__restrict tix_ = tix, *__restrict tiy_ = tiy, *__restrict tiz_ = tiz,
           *__restrict tjx_ = tjx, *__restrict tjy_ = tjy, *__restrict tjz_ = tjz;
    // Pass 1: the pairs' motion, gathered through the bonds' indices, and the kinematics.
#pragma GCC ivdep
    for (int l = 0; l < n; ++l) {
      const int i = bi[l], j = bj[l];
      const Vec3 ws = w[i] + w[j];
      const BondKinematics kin = bond_kinematics_rel(x[j] - x[i], v[i] - v[j], ws, w[i] - w[j], len0[l]);
      nx_[l] = kin.n.x; ny_[l] = kin.n.y; nz_[l] = kin.n.z;
      hx_[l] = kin.half_c.x; hy_[l] = kin.half_c.y; hz_[l] = kin.half_c.z;
      st_[l] = kin.strain;
      vtx_[l] = kin.vt.x; vty_[l] = kin.vt.y; vtz_[l] = kin.vt.z;
      wnx_[l] = kin.wn.x; wny_[l] = kin.wn.y; wnz_[l] = kin.wn.z;
      wtx_[l] = kin.wt.x; wty_[l] = kin.wt.y; wtz_[l] = kin.wt.z;
      sp_[l] = bond_spin_angle(ws, kin.n, dt);
    }
    // Pass 2: the stored vectors carried with the bond (only once it has a previous direction).
#pragma GCC ivdep
    for (int l = 0; l < n; ++l) {
      const Vec3 a = nrm[l], nn{nx_[l], ny_[l], nz_[l]};
      Vec3 tang = tan_[l], tors = tor[l], bend = ben[l];
      double cs, sn;
      spin_cos_sin_taylor(sp_[l], cs, sn);
      Vec3 t2 = tang, q2 = tors, b2 = bend;
      carry_bond_vectors(a, nn, cs, sn, t2, q2, b2);
      const bool turn = norm2(a) > 0;
      tang = select(turn, t2, tang);
      tors = select(turn, q2, tors);
      bend = select(turn, b2, bend);
      tx_[l] = tang.x; ty_[l] = tang.y; tz_[l] = tang.z;
      qx_[l] = tors.x; qy_[l] = tors.y; qz_[l] = tors.z;
      bx_[l] = bend.x; by_[l] = bend.y; bz_[l] = bend.z;
    }
    // Pass 3: the bond model, and the new state in place (a broken bond's stays as it was).
    const BondMaterialData one = materials[0];
    int broken_now = 0;
#pragma GCC ivdep
    for (int l = 0; l < n; ++l) {
      BondKinematics kin;
      kin.n = {nx_[l], ny_[l], nz_[l]};
      kin.half_c = {hx_[l], hy_[l], hz_[l]};
      kin.strain = st_[l];
      kin.vt = {vtx_[l], vty_[l], vtz_[l]};
      kin.wn = {wnx_[l], wny_[l], wnz_[l]};
      kin.wt = {wtx_[l], wty_[l], wtz_[l]};
      Vec3 tang{tx_[l], ty_[l], tz_[l]}, tors{qx_[l], qy_[l], qz_[l]}, bend{bx_[l], by_[l], bz_[l]};
      const double p0 = pls[l];
      double eps_p = p0;
      const BondGeometry g = BondGeometry::of(diam[l], len0[l]);
      BondMaterialData mat;
      if constexpr (kOneMaterial) mat = one;
      else mat = lane_material(materials[bm[l]]);
      const BondResult r = Model::update(mat, g, kin, BondState{tang, tors, bend, eps_p}, dt);
      const unsigned char was_broken = brk[l];
      const std::uint64_t frozen = -std::uint64_t(was_broken != 0);
      put(nrm[l], blend(frozen, nrm[l], kin.n));
      put(tan_[l], blend(frozen, tan_[l], tang));
      put(tor[l], blend(frozen, tor[l], tors));
      put(ben[l], blend(frozen, ben[l], bend));
      pls[l] = blend(frozen, p0, eps_p);
      yld[l] |= r.yielded & !was_broken;
      const bool breaks = r.broken & !was_broken;
      brk[l] = was_broken | breaks;
      broken_now += breaks;
      // A broken bond carries nothing from now on; the pair becomes an ordinary contact at once (the
      // contact loop checks the flag every step).
      const bool zero = was_broken | breaks;
      const Vec3 f = select(zero, Vec3{}, r.force_i), ti = select(zero, Vec3{}, r.torque_i),
                 tj = select(zero, Vec3{}, r.torque_j);
      fx_[l] = f.x; fy_[l] = f.y; fz_[l] = f.z;
      tix_[l] = ti.x; tiy_[l] = ti.y; tiz_[l] = ti.z;
      tjx_[l] = tj.x; tjy_[l] = tj.y; tjz_[l] = tj.z;
    }
    return broken_now;
  }
};

}  // namespace gp
