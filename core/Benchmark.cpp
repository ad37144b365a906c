#include "core/Benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>

#include <omp.h>

#include "core/ForceKernel.hpp"
#include "core/Integrator.hpp"
#include "core/ParticleFile.hpp"
#include "core/TimeStep.hpp"
#include "core/BondKernel.hpp"
#include "generators/BondGenerator.hpp"
#include "generators/GranulePacking.hpp"
#include "generators/RandomInsertion.hpp"

namespace gp {

namespace {

// The benchmark scene, identical to tests/benchmarks/liggghts/in.compress: spheres of 1 mm diameter,
// E 1e8 Pa, nu 0.25, e 0.5, mu 0.5 (particles and walls), die radius 12.5 mm, dt 1e-6 s, skin 0.1 mm,
// punch moving down at 0.05 m/s from the top of the bed.
constexpr double kDieRadius = 0.0125, kRadius = 0.0005, kDensity = 2500, kSkin = 1e-4, kDt = 1e-6, kPunchSpeed = 0.05;

System bench_system() {
  System s;
  s.materials = {Material{"bench", kDensity, 1e8, 0.25}};
  s.interactions.resize(1);
  Interaction ia;
  ia.restitution = 0.5;
  ia.sliding_friction = 0.5;
  s.interactions.set(0, 0, ia);
  s.gravity = {0, 0, -9.81};
  Wall die, floor;
  die.name = "die";
  die.type = Wall::Type::Cylinder;
  die.normal = {0, 0, 1};
  die.radius = kDieRadius;
  floor.name = "floor";
  floor.type = Wall::Type::Plane;
  floor.normal = {0, 0, 1};
  s.walls = {die, floor};
  s.search.skin = kSkin;
  s.sort_particles = true;
  return s;
}

std::unique_ptr<ForceKernel> bench_kernel(const System& s) {
  ContactLawVariant law;
  make_contact_law("hertz_mindlin", "none", law);
  return make_force_kernel(law, s, false);
}

void settle_bed(System& s, long n, std::ostream& out) {
  InsertionSpec ins;
  ins.count = n;
  ins.density = kDensity;
  ins.size.kind = SizeDistribution::Kind::Constant;
  ins.size.a = kRadius;
  ins.region.kind = InsertionRegion::Kind::Cylinder;
  ins.region.radius = kDieRadius;
  ins.region.zmin = 0;
  const double solid = n * 4.0 / 3.0 * M_PI * std::pow(kRadius, 3);
  ins.region.zmax = solid / 0.2 / (M_PI * kDieRadius * kDieRadius);
  ins.seed = 2026;
  insert_random(ins, s.p);
  auto k = bench_kernel(s);
  s.dt = 0.2 * rayleigh_time_step(s);
  rebuild_neighbors(s);
  k->compute(s);
  out << "bench: settling " << n << " spheres (dt " << s.dt << " s); this is done once and cached\n" << std::flush;
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    step(s, *k);
    if (s.step % 2000 == 0) {
      double vmax = 0;
      for (const auto& v : s.p.v) vmax = std::max(vmax, norm(v));
      out << "  t = " << s.time << " s, fastest " << vmax << " m/s\n" << std::flush;
      if ((s.time > 0.05 && vmax < 0.005) || s.time > 0.5) break;
    }
  }
  out << "  settled in " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
}

}  // namespace

// Bond-updates per second: a granule of about 4,000 particles and 30,000 elastic-plastic bonds,
// the bond loop alone (no contacts), particles vibrating slightly.
void bond_benchmark(const BenchOptions& o, const std::vector<int>& threads, std::ostream& out) {
  System s;
  s.materials = {Material{"m", 2600, 7e10, 0.2}};
  GranuleSpec g;
  g.diameter = 500e-6;
  g.porosity = 0.4;
  g.target_count = 4000;
  g.seed = 3;
  g.components = {{0, 2600, 1, 15e-6, 20e-6, 27e-6}};
  pack_granule(g, s.p);
  BondSpec bs;
  bs.max_gap = 0.3;
  bs.diameter_fraction = 0.5;
  generate_bonds(s.p, bs, s.bonds);
  BondMaterial m;
  m.young = 2e9;
  m.poisson = 0.184;
  m.yield_strength = 2e6;
  m.fracture_strain_tension = 0.5;
  s.bond_materials = {m};
  s.dt = 0.2 * std::min(bond_time_steps(s).axial, bond_time_steps(s).rotational);
  std::uint64_t st = 12345;
  auto u = [&] { st = st * 6364136223846793005ULL + 1442695040888963407ULL; return double(st >> 11) / 9007199254740992.0 - 0.5; };
  for (std::size_t i = 0; i < s.p.size(); ++i) { s.p.v[i] = {u() * 1e-3, u() * 1e-3, u() * 1e-3}; s.p.w[i] = {u(), u(), u()}; }
  for (int nt : threads) {
    omp_set_num_threads(nt);
    std::vector<double> secs;
    for (int rep = 0; rep < o.repeats; ++rep) {
      System q = s;
      auto k = make_bond_kernel("elastic_plastic");
      q.p.f.assign(q.p.size(), Vec3{});
      k->compute(q);
      const auto t0 = std::chrono::steady_clock::now();
      for (long i = 0; i < o.steps; ++i) {
        for (std::size_t p = 0; p < q.p.size(); ++p) q.p.x[p] += q.p.v[p] * q.dt;  // move a little
        k->compute(q);
      }
      secs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(secs.begin(), secs.end());
    const double med = secs[secs.size() / 2];
    out << "granupress-bonds particles=" << s.p.size() << " bonds=" << s.bonds.size() << " steps=" << o.steps
        << " threads=" << nt << " median_seconds=" << med << " bond_updates_per_s=" << double(s.bonds.size()) * o.steps / med
        << "\n";
  }
}

int run_benchmark(const BenchOptions& o, std::ostream& out) {
  std::vector<int> threads = o.thread_counts;
  if (threads.empty()) {
    threads.push_back(1);
    if (omp_get_num_procs() > 1) threads.push_back(omp_get_num_procs());
  }
  if (o.what == "bonds" || o.what == "all") bond_benchmark(o, threads, out);
  if (o.what == "bonds") return 0;
  System base = bench_system();
  if (std::filesystem::exists(o.bed_cache)) {
    read_particle_csv(o.bed_cache, kDensity, 0, base.p);
    out << "bench: bed loaded from " << o.bed_cache << " (" << base.p.size() << " spheres)\n";
  } else {
    settle_bed(base, o.particles, out);
    base.p.v.assign(base.p.size(), Vec3{});
    base.p.w.assign(base.p.size(), Vec3{});
    if (std::filesystem::path(o.bed_cache).has_parent_path())
      std::filesystem::create_directories(std::filesystem::path(o.bed_cache).parent_path());
    write_particle_csv(o.bed_cache, base.p);
    out << "bench: bed saved to " << o.bed_cache << "\n";
  }
  if (!o.lammps_data.empty()) {
    write_lammps_data(o.lammps_data, base.p, {kDensity});
    out << "bench: LIGGGHTS data file " << o.lammps_data << "\n";
  }
  double top = 0;
  for (std::size_t i = 0; i < base.p.size(); ++i) top = std::max(top, base.p.x[i].z + base.p.r[i]);

  out << std::setprecision(4);
  for (int nt : threads) {
    omp_set_num_threads(nt);
    std::vector<double> secs;
    double contacts = 0, pairs = 0;
    for (int rep = 0; rep < o.repeats; ++rep) {
      System s = base;
      s.p.v.assign(s.p.size(), Vec3{});
      s.p.w.assign(s.p.size(), Vec3{});
      Wall punch;
      punch.name = "punch";
      punch.type = Wall::Type::Plane;
      punch.normal = {0, 0, -1};
      punch.point = {0, 0, top};
      MotionStage press;
      press.kind = MotionStage::Kind::Move;
      press.velocity = {0, 0, -kPunchSpeed};
      punch.motion.stages = {press};
      s.walls.push_back(punch);
      s.dt = kDt;
      auto k = bench_kernel(s);
      rebuild_neighbors(s);
      k->compute(s);
      for (int i = 0; i < 300; ++i) step(s, *k);  // warm-up, as in the LIGGGHTS input
      double csum = 0, psum = 0;
      const long rebuilds0 = s.search.rebuilds;
      const auto t0 = std::chrono::steady_clock::now();
      for (long i = 0; i < o.steps; ++i) {
        step(s, *k);
        int wc = 0;
        for (const auto& w : s.walls) wc += w.contacts;
        csum += s.contacts_pp + wc;
        psum += double(s.pairs.size());
      }
      secs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      contacts = csum / o.steps;
      pairs = psum / o.steps;
      if (rep == 0)
        out << "  (" << s.search.rebuilds - rebuilds0 << " neighbour rebuilds in " << o.steps << " steps, "
            << s.pairs.cross_pair.size() << " of " << s.pairs.size() << " pairs cross thread blocks, punch stress "
            << s.walls.back().normal_force / (M_PI * kDieRadius * kDieRadius) << " Pa at the end)\n";
    }
    std::sort(secs.begin(), secs.end());
    const double med = secs[secs.size() / 2];
    const double ps = double(base.p.size()) * o.steps / med;
    out << "granupress particles=" << base.p.size() << " steps=" << o.steps << " threads=" << nt << " median_seconds=" << med
        << " min_seconds=" << secs.front() << " max_seconds=" << secs.back() << " particle_steps_per_s=" << ps
        << " contacts=" << contacts << " contact_updates_per_s=" << contacts * o.steps / med << " neighbor_pairs=" << pairs
        << " pair_updates_per_s=" << pairs * o.steps / med << "\n";
  }
  return 0;
}

}  // namespace gp
