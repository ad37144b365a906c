#include "core/engine/BondKernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <omp.h>

#include "core/engine/BondBatch.hpp"
#include "models/BondLaws.hpp"
#include "models/ElasticPlasticBond.hpp"

namespace gp {

namespace {

template <class Model>
class BondKernelImpl final : public BondKernel {
 public:
  std::string name() const override { return Model::kName; }

  using BondKernel::compute;
  void compute(System& s, const double dt) override {
    BondList& b = s.bonds;
    Particles& p = s.p;
    const int n = int(p.size());
    const int nthreads = omp_get_max_threads();
    params_.assign(s.bond_materials.begin(), s.bond_materials.end());
    const BondMaterialData* materials = params_.data();
    const bool one_material = params_.size() == 1;  // bond materials are indices below their count
    // No bond can spin faster about its axis than its faster particle: with every |w| dt below the
    // Taylor limit no range needs the check.
    double w2max = 0;
#pragma omp parallel for reduction(max : w2max) schedule(static)
    for (int q = 0; q < n; ++q) w2max = std::max(w2max, norm2(p.w[q]));
    const bool any_fast = std::sqrt(w2max) * dt >= kSpinTaylorLimit;
    split(b, n, nthreads);
    if (int(threads_.size()) < nthreads) threads_.resize(nthreads);
    int broken_now = 0;
    // Each thread updates its own run of bonds, in ranges of one batch (core/engine/BondBatch.hpp), or
    // by the scalar path where a bond spins 1e-2 rad or more in one step (cos and sin), and adds the
    // forces straight onto the particles it owns.
#pragma omp parallel num_threads(nthreads) reduction(+ : broken_now)
    // (A team smaller than asked for, as OMP_DYNAMIC allows, takes the runs in turn.)
    for (int t = omp_get_thread_num(); t < nthreads; t += omp_get_num_threads()) {
      PerThread& mine = threads_[t];
      mine.deferred.clear();
      const int own_lo = own_[t], own_hi = own_[t + 1];
      BondBatch& batch = mine.batch;
      for (int k0 = split_[t]; k0 < split_[t + 1]; k0 += BondBatch::kSize) {
        const int k1 = std::min(split_[t + 1], k0 + BondBatch::kSize);
        if (!any_fast || !BondBatch::has_fast_spin(b, p, dt, k0, k1)) {
          broken_now += one_material ? batch.evaluate<Model, true>(b, p, materials, dt, k0, k1)
                                     : batch.evaluate<Model, false>(b, p, materials, dt, k0, k1);
        } else {
          for (int k = k0; k < k1; ++k) broken_now += update_scalar(s, k, dt, batch, k - k0);
        }
        for (int k = k0; k < k1; ++k) {
          const int l = k - k0;
          const Vec3 f{batch.fx[l], batch.fy[l], batch.fz[l]};
          const Vec3 ti{batch.tix[l], batch.tiy[l], batch.tiz[l]}, tj{batch.tjx[l], batch.tjy[l], batch.tjz[l]};
          add(p, b.i[k], f, ti, own_lo, own_hi, mine.deferred);
          add(p, b.j[k], -f, tj, own_lo, own_hi, mine.deferred);
        }
      }
    }
    s.bonds_broken += broken_now;
    // The ends that reached into another thread's particles, in thread order (the same sums for the
    // same thread count).
    for (int t = 0; t < nthreads; ++t)
      for (const Deferred& d : threads_[t].deferred) {
        p.f[d.particle] += d.force;
        p.t[d.particle] += d.torque;
      }
  }

  // One intact bond's update, the reference form of the batch's lanes, its forces and torques
  // written into lane l of the batch; returns 1 if it broke.
  int update_scalar(System& s, int k, const double dt, BondBatch& out, int l) {
    BondList& b = s.bonds;
    const Particles& p = s.p;
    const auto put_lane = [&](const Vec3& f, const Vec3& ti, const Vec3& tj) {
      out.fx[l] = f.x; out.fy[l] = f.y; out.fz[l] = f.z;
      out.tix[l] = ti.x; out.tiy[l] = ti.y; out.tiz[l] = ti.z;
      out.tjx[l] = tj.x; out.tjy[l] = tj.y; out.tjz[l] = tj.z;
    };
    if (b.broken[k]) { put_lane({}, {}, {}); return 0; }
    const int i = b.i[k], j = b.j[k];
    const BondKinematics kin = bond_kinematics(p.x[i], p.x[j], p.v[i], p.v[j], p.w[i], p.w[j], b.length0[k]);
    // Carry the stored vectors along with the bond: its turn since the last step, then the
    // mean spin of the two particles about the bond axis.
    if (norm2(b.normal[k]) > 0) {
      const Vec3 a = b.normal[k];
      double cs, sn;
      spin_cos_sin(bond_spin_angle(p.w[i] + p.w[j], kin.n, dt), cs, sn);
      carry_bond_vectors(a, kin.n, cs, sn, b.tangential[k], b.torsion[k], b.bending[k]);
    }
    b.normal[k] = kin.n;
    const BondGeometry g = BondGeometry::of(b.diameter[k], b.length0[k]);
    const BondResult r = Model::update(s.bond_materials[b.material[k]], g, kin,
                                       BondState{b.tangential[k], b.torsion[k], b.bending[k], b.plastic_strain[k]}, dt);
    if (r.yielded) b.yielded[k] = 1;
    if (r.broken) {
      b.broken[k] = 1;
      put_lane({}, {}, {});
      return 1;
    }
    put_lane(r.force_i, r.torque_i, r.torque_j);
    return 0;
  }

  double bond_energy(const System& s) const override {
    const BondList& b = s.bonds;
    double e = 0;
    for (std::size_t k = 0; k < b.size(); ++k) {
      if (b.broken[k]) continue;
      const BondMaterial& m = s.bond_materials[b.material[k]];
      const BondGeometry g = BondGeometry::of(b.diameter[k], b.length0[k]);
      const double L = norm(s.p.x[b.j[k]] - s.p.x[b.i[k]]);
      const double eps = (L - g.L0) / g.L0 - b.plastic_strain[k];
      const double G = m.shear();
      e += 0.5 * m.young * g.A * g.L0 * eps * eps;                      // normal: 1/2 (E A/L0) (L0 eps)^2
      e += 0.5 * G * g.A / g.L0 * norm2(b.tangential[k]);               // shear
      e += 0.5 * norm2(b.torsion[k]) * g.L0 / (G * g.J);                // torsion: M^2 / (2 k)
      e += 0.5 * norm2(b.bending[k]) * g.L0 / (m.young * g.I);          // bending
    }
    return e;
  }

 private:
  struct Deferred {
    int particle;
    Vec3 force, torque;
  };
  struct PerThread {
    BondBatch batch;                 // the kinematics and results of its current range
    std::vector<Deferred> deferred;  // the ends of its bonds on particles another thread owns
  };

  // One contiguous run of bonds per thread, cut where a bond's first particle changes, and the
  // particles each thread owns: from its first bond's first particle to the next thread's (bonds are
  // sorted by their particles after every particle re-sort, core/engine/Integrator.cpp, so nearly
  // every end falls inside; the boundaries are kept increasing, so whatever the order the owned
  // ranges never overlap and the result is only slower).
  void split(const BondList& b, int n, int nthreads) {
    const int nb = int(b.size());
    split_.assign(nthreads + 1, nb);
    own_.assign(nthreads + 1, n);
    split_[0] = 0;
    own_[0] = 0;
    for (int t = 1; t < nthreads; ++t) {
      int k = int(std::int64_t(nb) * t / nthreads);
      while (k > split_[t - 1] && k < nb && b.i[k - 1] == b.i[k]) --k;
      split_[t] = std::max(k, split_[t - 1]);
      own_[t] = std::max(own_[t - 1], split_[t] < nb ? b.i[split_[t]] : n);
    }
  }
  static inline void add(Particles& p, int q, const Vec3& f, const Vec3& t, int own_lo, int own_hi,
                         std::vector<Deferred>& deferred) {
    if (q >= own_lo && q < own_hi) {
      p.f[q] += f;
      p.t[q] += t;
    } else {
      deferred.push_back({q, f, t});
    }
  }

  std::vector<PerThread> threads_;
  std::vector<int> split_, own_;
  std::vector<BondMaterialData> params_;  // the scene's bond materials without their names
};

}  // namespace

namespace {
template <class... Law>
std::unique_ptr<BondKernel> make_from(TypeList<Law...>, const std::string& model) {
  std::unique_ptr<BondKernel> k;
  ((model == Law::kName ? (k = std::make_unique<BondKernelImpl<Law>>(), true) : false) || ...);
  return k;
}
}  // namespace

std::unique_ptr<BondKernel> make_bond_kernel(const std::string& model) { return make_from(BondLaws{}, model); }

BondTimeSteps bond_time_steps(const System& s) {
  BondTimeSteps t;
  const BondList& b = s.bonds;
  if (b.size() == 0) return t;
  // Gershgorin row sums; a particle held fixed (inv_m = 0) adds nothing to its neighbours' rows.
  std::vector<double> wa(s.p.size(), 0.0), wr(s.p.size(), 0.0);
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.broken[k]) continue;
    const BondMaterial& m = s.bond_materials[b.material[k]];
    const BondGeometry g = BondGeometry::of(b.diameter[k], b.length0[k]);
    const int i = b.i[k], j = b.j[k];
    const double kb = std::max(m.young, m.shear()) * g.A / g.L0, kr = m.young * g.I / g.L0;
    const double mi = s.p.inv_m[i], mj = s.p.inv_m[j], ii = s.p.inv_inertia[i], ij = s.p.inv_inertia[j];
    const double cm = std::sqrt(mi * mj), ci = std::sqrt(ii * ij);
    wa[i] += kb * (mi + cm);
    wa[j] += kb * (mj + cm);
    wr[i] += kr * (ii + ci);
    wr[j] += kr * (ij + ci);
  }
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    if (wa[i] > 0) t.axial = std::min(t.axial, 2 / std::sqrt(wa[i]));
    if (wr[i] > 0) t.rotational = std::min(t.rotational, 2 / std::sqrt(wr[i]));
  }
  return t;
}

}  // namespace gp
