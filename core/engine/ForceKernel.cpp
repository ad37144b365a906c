#include "core/engine/ForceKernel.hpp"

#include "core/engine/ContactBatch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

namespace gp {

namespace {

template <class Law>
class ContactForceKernel final : public ForceKernel {
  using Elastic = typename Law::ElasticModel;
  using Rolling = typename Law::RollingModel;
  using Params = typename Elastic::Params;
  static constexpr bool kPlastic = ContactBatch<Elastic>::kPlastic;

 public:
  ContactForceKernel(const System& s, const ContactOptions& o) : options_(o) { make_params(s); }

  // The per-pair parameters, from the interaction table as it is now (once per change, not per step).
  void make_params(const System& s) {
    nm_ = int(s.materials.size());
    params_.resize(nm_ * nm_);
    for (int a = 0; a < nm_; ++a)
      for (int b = 0; b < nm_; ++b)
        params_[a * nm_ + b] = Elastic::make(s.materials[a], s.materials[b], s.interactions.get(a, b), options_);
    version_ = s.interactions.version;
  }

  std::string name() const override { return Law::name(); }

  using ForceKernel::compute;
  void compute(System& s, double dt) override {
    if (s.interactions.version != version_) make_params(s);
    // Bonded pairs exchange no contact force while the bond holds only with contact_between_bonded
    // off: checked only then (a scene without bonds runs the pass without the check; measured in
    // tests/benchmarks/README.md, what the bond machinery costs a scene without bonds).
    if (s.pairs.bond.empty() || s.contact_between_bonded) pair_pass<false>(s, dt);
    else pair_pass<true>(s, dt);
    // Walls, one after another; a particle appears once per wall list, so no races.
    for (std::size_t wi = 0; wi < s.walls.size(); ++wi) wall_forces(s, s.walls[wi], s.wall_contacts[wi], dt);
  }

  std::size_t scratch_bytes() const override { return (cross_force_.capacity() + cross_torque_.capacity()) * sizeof(Vec3); }

  template <bool HasBonds>
  void pair_pass(System& s, const double dt) {
    Particles& p = s.p;
    PairList& pl = s.pairs;
    const int nb = pl.nblocks();
    if (int(batches_.size()) < nb) batches_.resize(nb);  // once per thread count, not per step
    cross_force_.resize(pl.cross_pair.size());
    cross_torque_.resize(pl.cross_pair.size());
    const Vec3 g = s.gravity;
    int contacts = 0;

    const Vec3* __restrict x = p.x.data();
    const Vec3* __restrict v = p.v.data();
    const Vec3* __restrict w = p.w.data();
    Vec3* __restrict f = p.f.data();
    Vec3* __restrict t = p.t.data();
    const double* __restrict r = p.r.data();
    const double* __restrict m = p.m.data();
    const double* __restrict inv_inertia = p.inv_inertia.data();
    const int* __restrict mat = p.material.data();
    const int* __restrict off = pl.offset.data();
    const int* __restrict second = pl.second.data();
    const int* __restrict slot = pl.cross_slot.data();
    ContactState* __restrict st = pl.state.data();
    Vec3* __restrict cf = cross_force_.data();
    Vec3* __restrict ct = cross_torque_.data();
    const Params* __restrict prm = params_.data();
    const int nm = nm_;

    const int* __restrict pair_bond = pl.bond.data();
    const unsigned char* __restrict bond_broken = s.bonds.broken.data();
    // Phase A: each block's pairs; both particles updated directly unless the second is in a later block.
#pragma omp parallel for schedule(static, 1) reduction(+ : contacts)
    for (int b = 0; b < nb; ++b) {
      const int i0 = pl.block[b], i1 = pl.block[b + 1];
      for (int i = i0; i < i1; ++i) {
        f[i] = g * m[i];
        t[i] = Vec3{};
      }
      ContactBatch<Elastic>& batch = batches_[b];
      batch.n = 0;
      // Scatter a full batch: history back, forces and torques to both particles, in pair order.
      auto flush = [&] {
        batch.evaluate(prm, dt);
        for (int l = 0; l < batch.n; ++l) {
          const int k = batch.pair[l], i = batch.pi[l], j = batch.pj[l];
          st[k].xi = {batch.xix[l], batch.xiy[l], batch.xiz[l]};
          if constexpr (kPlastic) st[k].dmax = batch.dmax[l];
          const Vec3 n{batch.nx[l], batch.ny[l], batch.nz[l]};
          const Vec3 ft{batch.ftx[l], batch.fty[l], batch.ftz[l]};
          const Vec3 fi = ft - n * batch.fn[l];
          // Torques from the tangential force: r_i n x Ft on i, r_j n x Ft on j (both same sign).
          const Vec3 nxft = cross(n, ft);
          Vec3 ti = nxft * r[i], tj = nxft * r[j];
          if constexpr (Rolling::kActive) {
            const ContactForce c{batch.fn[l], batch.fn_el[l], batch.kt[l], ft};
            Rolling::torque(prm[batch.prm[l]], batch.kinematics(l), c, st[k], w[i], w[j], r[i], r[j], inv_inertia[i],
                            inv_inertia[j], dt, ti, tj);
          }
          f[i] += fi;
          t[i] += ti;
          if (slot[k] < 0) {
            f[j] -= fi;
            t[j] += tj;
          } else {
            cf[slot[k]] = fi;
            ct[slot[k]] = tj;
          }
        }
        batch.n = 0;
      };
      for (int i = i0; i < i1; ++i) {
        const Vec3 xi = x[i], vi = v[i], wri = w[i] * r[i];
        const double ri = r[i], mi = m[i];
        const int prow = mat[i] * nm;
        for (int k = off[i]; k < off[i + 1]; ++k) {
          const int j = second[k];
          const Vec3 d = x[j] - xi;
          const double dist2 = norm2(d);
          const double rsum = ri + r[j];
          bool skip = dist2 >= rsum * rsum;
          if constexpr (HasBonds) skip = skip || (pair_bond[k] >= 0 && !bond_broken[pair_bond[k]]);
          if (skip) {
            // Forget a separated pair's history; one with none is left alone (no store per pair and step).
            if (has_history(st[k])) st[k] = ContactState{};
            if (slot[k] >= 0) { cf[slot[k]] = Vec3{}; ct[slot[k]] = Vec3{}; }
            continue;
          }
          ++contacts;
          // The kinematics (a square root, divisions) run over the batch's lanes, vectorised.
          batch.push(k, i, j, prow + mat[j], d, dist2, vi - v[j], wri + w[j] * r[j], ri, r[j], mi, m[j], st[k].xi, st[k].dmax);
          if (batch.n == ContactBatch<Elastic>::kSize) flush();
        }
      }
      flush();
    }
    s.contacts_pp = contacts;

    // Phase B: shares of cross-block pairs, added by the thread that owns the second particle.
    if (nb > 1) {
#pragma omp parallel for schedule(static, 1)
      for (int b = 0; b < nb; ++b)
        for (int q = pl.cross_offset[b]; q < pl.cross_offset[b + 1]; ++q) {
          const int j = second[pl.cross_pair[q]];
          f[j] -= cf[q];
          t[j] += ct[q];
        }
    }

  }

  void wall_forces(System& s, Wall& wall, WallContactList& wl, const double dt) {
    Particles& p = s.p;
    const int nc = int(wl.particle.size());
    const Vec3 vw = wall.velocity;
    const int wm = wall.material;
    double fx = 0, fy = 0, fz = 0, fnsum = 0, power = 0, ksum = 0;
    int contacts = 0;
    // Only a servo wall needs its contact stiffness (its gain).
    bool servo = false;
    for (const MotionStage& st : wall.motion.stages) servo = servo || st.kind == MotionStage::Kind::Servo;
#pragma omp parallel for schedule(static) reduction(+ : fx, fy, fz, fnsum, power, contacts, ksum)
    for (int c = 0; c < nc; ++c) {
      const int i = wl.particle[c];
      double dist;
      ContactKinematics ck;
      if (!wall.distance(p.x[i], dist, ck.n) || dist >= p.r[i]) {
        wl.state[c] = ContactState{};
        continue;
      }
      ++contacts;
      ck.delta = p.r[i] - dist;
      ck.rstar = p.r[i];
      ck.mstar = p.m[i];
      const Vec3 vrel = p.v[i] + cross(p.w[i] * p.r[i], ck.n) - vw;
      ck.vn = dot(vrel, ck.n);
      ck.vt = vrel - ck.n * ck.vn;
      const Params& pp = params_[p.material[i] * nm_ + wm];
      ContactForce cf;
      if constexpr (kPlastic) cf = Elastic::force(pp, ck, wl.state[c].xi, wl.state[c].dmax, dt);
      else cf = Elastic::force(pp, ck, wl.state[c].xi, dt);
      const Vec3 fp = cf.ft - ck.n * cf.fn;
      Vec3 ti = cross(ck.n, cf.ft) * p.r[i], tw{};
      if constexpr (Rolling::kActive)
        Rolling::torque(pp, ck, cf, wl.state[c], p.w[i], Vec3{}, p.r[i], 0.0, p.inv_inertia[i], 0.0, dt, ti, tw);
      p.f[i] += fp;
      p.t[i] += ti;
      fx -= fp.x; fy -= fp.y; fz -= fp.z;
      fnsum += cf.fn;
      power += dot(fp, vw);
      if (servo) ksum += Elastic::kTangentOverSecant * cf.fn_el / ck.delta;
    }
    wall.force = {fx, fy, fz};
    wall.normal_force = fnsum;
    wall.contacts = contacts;
    wall.power = power;
    wall.normal_stiffness = ksum;
  }

  static double energy(const Params& pp, double rstar, double delta, const ContactState& st) {
    if constexpr (kPlastic) return Elastic::normal_energy(pp, rstar, delta, st.dmax);
    else return Elastic::normal_energy(pp, rstar, delta);
  }

  double contact_energy(const System& s) const override {
    const Particles& p = s.p;
    double e = 0;
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
      // A pair whose bond replaces its contact stores no contact energy (its overlap is the bond's
      // compression, counted by the bond kernel).
      if (contact_replaced_by_bond(s, k)) continue;
      const int i = s.pairs.first[k], j = s.pairs.second[k];
      const double delta = p.r[i] + p.r[j] - norm(p.x[j] - p.x[i]);
      if (delta > 0) e += energy(params_[p.material[i] * nm_ + p.material[j]], p.r[i] * p.r[j] / (p.r[i] + p.r[j]), delta, s.pairs.state[k]);
    }
    for (std::size_t wi = 0; wi < s.walls.size(); ++wi)
      for (std::size_t c = 0; c < s.wall_contacts[wi].particle.size(); ++c) {
        const int i = s.wall_contacts[wi].particle[c];
        double dist;
        Vec3 n;
        if (s.walls[wi].distance(p.x[i], dist, n) && dist < p.r[i])
          e += energy(params_[p.material[i] * nm_ + s.walls[wi].material], p.r[i], p.r[i] - dist, s.wall_contacts[wi].state[c]);
      }
    return e;
  }

  double min_contact_time(const System& s, double v) const override {
    const Particles& p = s.p;
    std::vector<double> rmin(nm_, std::numeric_limits<double>::infinity()), mmin(nm_, 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int a = p.material[i];
      if (p.r[i] < rmin[a]) { rmin[a] = p.r[i]; mmin[a] = p.m[i]; }
    }
    double tmin = std::numeric_limits<double>::infinity();
    for (int a = 0; a < nm_; ++a) {
      if (!std::isfinite(rmin[a])) continue;
      for (int b = 0; b < nm_; ++b) {
        if (!s.interactions.has(a, b)) continue;
        const Params& pp = params_[a * nm_ + b];
        if (std::isfinite(rmin[b]))
          tmin = std::min(tmin, Elastic::contact_time(pp, rmin[a] * rmin[b] / (rmin[a] + rmin[b]),
                                                      mmin[a] * mmin[b] / (mmin[a] + mmin[b]), v));
      }
      for (const Wall& w : s.walls)
        if (s.interactions.has(a, w.material))
          tmin = std::min(tmin, Elastic::contact_time(params_[a * nm_ + w.material], rmin[a], mmin[a], v));
    }
    return tmin;
  }

 private:
  int nm_ = 0;
  std::vector<Params> params_;
  ContactOptions options_;
  long version_ = 0;
  std::vector<ContactBatch<Elastic>> batches_;  // one per thread block
  // Cross-block shares of the last pass (see PairList): force and torque on the second particle.
  std::vector<Vec3> cross_force_, cross_torque_;
};

}  // namespace

std::unique_ptr<ForceKernel> make_force_kernel(const ContactLawVariant& law, const System& s, const ContactOptions& o) {
  return std::visit(
      [&](auto l) -> std::unique_ptr<ForceKernel> {
        return std::make_unique<ContactForceKernel<decltype(l)>>(s, o);
      },
      law);
}

}  // namespace gp
