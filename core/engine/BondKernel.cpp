#include "core/engine/BondKernel.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "core/engine/BondBatch.hpp"
#include "models/BondLaws.hpp"
#include "models/ElasticPlasticBond.hpp"

namespace gp {

void BondIndex::build(const BondList& b, std::size_t n) {
  offset.assign(n + 1, 0);
  for (std::size_t k = 0; k < b.size(); ++k) { offset[b.i[k] + 1]++; offset[b.j[k] + 1]++; }
  for (std::size_t p = 0; p < n; ++p) offset[p + 1] += offset[p];
  entry.resize(offset[n]);
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (std::size_t k = 0; k < b.size(); ++k) { entry[fill[b.i[k]]++] = int(2 * k); entry[fill[b.j[k]]++] = int(2 * k + 1); }
}

namespace {

template <class Model>
class BondKernelImpl final : public BondKernel {
 public:
  std::string name() const override { return Model::kName; }

  using BondKernel::compute;
  void compute(System& s, const double dt) override {
    BondList& b = s.bonds;
    Particles& p = s.p;
    const int nb = int(b.size());
    if (s.bonds_changed) {
      index_.build(b, p.size());
      s.bonds_changed = false;
    }
    force_.resize(nb);
    ti_.resize(nb);
    tj_.resize(nb);
    params_.assign(s.bond_materials.begin(), s.bond_materials.end());
    const BondMaterialData* materials = params_.data();
    const BondBatchOut out{force_.data(), ti_.data(), tj_.data()};
    // No bond can spin faster about its axis than its faster particle: with every |w| dt below the
    // Taylor limit no range needs the check.
    double w2max = 0;
#pragma omp parallel for reduction(max : w2max) schedule(static)
    for (int q = 0; q < int(p.size()); ++q) w2max = std::max(w2max, norm2(p.w[q]));
    const bool any_fast = std::sqrt(w2max) * dt >= kSpinTaylorLimit;
    int broken_now = 0;
    // Bonds in ranges of one batch, each updated in place by one vectorised loop
    // (core/engine/BondBatch.hpp), or by the scalar path where a bond spins 1e-2 rad or more in one
    // step (cos and sin).
    if (int(batches_.size()) < omp_get_max_threads()) batches_.resize(omp_get_max_threads());
#pragma omp parallel reduction(+ : broken_now)
    {
    BondBatch& batch = batches_[omp_get_thread_num()];
#pragma omp for schedule(static)
    for (int k0 = 0; k0 < nb; k0 += BondBatch::kSize) {
      const int k1 = std::min(nb, k0 + BondBatch::kSize);
      if (!any_fast || !BondBatch::has_fast_spin(b, p, dt, k0, k1)) {
        broken_now += batch.evaluate<Model>(b, p, materials, dt, k0, k1, out);
        continue;
      }
      for (int k = k0; k < k1; ++k) {
        if (b.broken[k]) force_[k] = ti_[k] = tj_[k] = Vec3{};
        else broken_now += update_scalar(s, k, dt);
      }
    }
    }
    s.bonds_broken += broken_now;
    const int n = int(p.size());
#pragma omp parallel for schedule(static)
    for (int q = 0; q < n; ++q) {
      Vec3 f{}, t{};
      for (int m = index_.offset[q]; m < index_.offset[q + 1]; ++m) {
        const int e = index_.entry[m], k = e >> 1;
        if (e & 1) { f -= force_[k]; t += tj_[k]; }
        else { f += force_[k]; t += ti_[k]; }
      }
      p.f[q] += f;
      p.t[q] += t;
    }
  }

  // One intact bond's update, the reference form of the batch's lanes; returns 1 if it broke.
  int update_scalar(System& s, int k, const double dt) {
    BondList& b = s.bonds;
    const Particles& p = s.p;
    const int i = b.i[k], j = b.j[k];
    const BondKinematics kin = bond_kinematics(p.x[i], p.x[j], p.v[i], p.v[j], p.w[i], p.w[j], b.length0[k]);
    // Carry the stored vectors along with the bond: its turn since the last step, then the
    // mean spin of the two particles about the bond axis.
    if (norm2(b.normal[k]) > 0) {
      const Vec3 a = b.normal[k];
      double cs, sn;
      spin_cos_sin(0.5 * dot(p.w[i] + p.w[j], kin.n) * dt, cs, sn);
      carry_bond_vectors(a, kin.n, cs, sn, b.tangential[k], b.torsion[k], b.bending[k]);
    }
    b.normal[k] = kin.n;
    const BondGeometry g = BondGeometry::of(b.diameter[k], b.length0[k]);
    const BondResult r = Model::update(s.bond_materials[b.material[k]], g, kin,
                                       BondState{b.tangential[k], b.torsion[k], b.bending[k], b.plastic_strain[k]}, dt);
    if (r.yielded) b.yielded[k] = 1;
    if (r.broken) {
      b.broken[k] = 1;
      force_[k] = ti_[k] = tj_[k] = Vec3{};
      return 1;
    }
    force_[k] = r.force_i;
    ti_[k] = r.torque_i;
    tj_[k] = r.torque_j;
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
  BondIndex index_;
  std::vector<Vec3> force_, ti_, tj_;
  std::vector<BondBatch> batches_;  // one per thread: the kinematics of its current range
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
