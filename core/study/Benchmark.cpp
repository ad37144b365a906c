#include "core/study/Benchmark.hpp"

#include <numbers>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>

#include <omp.h>

#include "core/engine/ForceKernel.hpp"
#include "core/engine/Integrator.hpp"
#include "core/study/MemoryBandwidth.hpp"
#include "core/io/ParticleFile.hpp"
#include "core/engine/TimeStep.hpp"
#include "core/engine/BondKernel.hpp"
#include "generators/BondGenerator.hpp"
#include "generators/GranulePacking.hpp"
#include "generators/RandomInsertion.hpp"

namespace gp {

namespace {

// The benchmark scene, identical to tests/benchmarks/liggghts/in.compress: spheres of 1 mm diameter,
// E 1e8 Pa, nu 0.25, e 0.5, mu 0.5 (particles and walls), die radius 12.5 mm, dt 1e-6 s, skin 0.1 mm,
// punch moving down at 0.05 m/s from the top of the bed. The 20,000-sphere bed (the LIGGGHTS one)
// is settled in a die of 12.5 mm; other counts in a die scaled by (N / 20000)^(1/3), so that every
// bed has the same shape (height / diameter) and the cost per particle compares like with like.
constexpr double kDieRadius = 0.0125, kRadius = 0.0005, kDensity = 2500, kSkin = 1e-4, kDt = 1e-6, kPunchSpeed = 0.05;

double settle_die_radius(long n) { return kDieRadius * std::cbrt(double(n) / 20000.0); }

// The die a loaded bed was settled in: its outermost sphere touches it.
double bed_die_radius(const Particles& p) {
  double r = 0;
  for (std::size_t i = 0; i < p.size(); ++i) r = std::max(r, std::hypot(p.x[i].x, p.x[i].y) + p.r[i]);
  return r;
}

System bench_system(double die_radius) {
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
  die.radius = die_radius;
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
  return make_force_kernel(law, s);
}

void settle_bed(System& s, long n, std::ostream& out) {
  InsertionSpec ins;
  ins.count = n;
  ins.density = kDensity;
  ins.size.kind = SizeDistribution::Kind::Constant;
  ins.size.a = kRadius;
  ins.region.kind = InsertionRegion::Kind::Cylinder;
  const double R = s.walls[0].radius;
  ins.region.radius = R;
  ins.region.zmin = 0;
  const double solid = n * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3);
  ins.region.zmax = solid / 0.2 / (std::numbers::pi * R * R);
  ins.seed = 2026;
  insert_random(ins, s.p);
  auto k = bench_kernel(s);
  s.dt = 0.2 * rayleigh_time_step(s);
  rebuild_neighbors(s);
  k->compute(s);
  out << "bench: settling " << n << " spheres in a die of radius " << R * 1e3 << " mm (dt " << s.dt << " s); this is done once and cached\n" << std::flush;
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

// The bytes one bond update must move between memory and the core with the bond kernel as written
// (core/engine/BondKernel.cpp, core/engine/BondBatch.hpp), each array element counted once per pass
// as in STREAM (no write-allocate): the bond loop reads the bond's geometry and state and writes its
// state in place (the batch's kinematics and results stay in L1 and are not counted); the particle
// arrays (x, v, w read; f, t read and written as the forces are added; the benchmark's own
// x += v dt) are shared by about ten bond ends each and counted once per particle.
double bond_update_bytes(const System& s) {
  const BondList& b = s.bonds;
  const double vec = sizeof(Vec3), dbl = sizeof(double), idx = sizeof(int), flag = sizeof(unsigned char);
  const double bond_read = 2 * idx + 2 * dbl + idx + 2 * flag  // i, j, diameter, length0, material, broken, yielded
                           + 4 * vec + dbl;                    // normal, tangential, torsion, bending, plastic strain
  const double bond_write = 4 * vec + dbl + 2 * flag;
  const double per_particle = 3 * vec + 2 * 2 * vec + 3 * vec;
  return bond_read + bond_write + per_particle * double(s.p.size()) / double(b.size());
}

// One set of bonds timed with each thread count; `steps` bond loops per repeat.
void time_bonds(const System& s, const char* label, long steps, int repeats, const std::vector<int>& threads,
                const std::vector<double>& triad_bytes_per_s, std::ostream& out) {
  const double bytes = bond_update_bytes(s);
  for (std::size_t t = 0; t < threads.size(); ++t) {
    const int nt = threads[t];
    omp_set_num_threads(nt);
    std::vector<double> secs;
    for (int rep = 0; rep < repeats; ++rep) {
      System q = s;
      auto k = make_bond_kernel("elastic_plastic");
      q.p.f.assign(q.p.size(), Vec3{});
      k->compute(q);
      const auto t0 = std::chrono::steady_clock::now();
      for (long i = 0; i < steps; ++i) {
        const int n = int(q.p.size());
#pragma omp parallel for schedule(static)
        for (int p = 0; p < n; ++p) q.p.x[p] += q.p.v[p] * q.dt;  // move a little
        k->compute(q);
      }
      secs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(secs.begin(), secs.end());
    const double med = secs[secs.size() / 2];
    const double ups = double(s.bonds.size()) * steps / med;
    const double bw = triad_bytes_per_s[t];
    out << "granupress-bonds set=" << label << " particles=" << s.p.size() << " bonds=" << s.bonds.size()
        << " steps=" << steps << " threads=" << nt << " median_seconds=" << med << " bond_updates_per_s=" << ups
        << " bytes_per_update=" << bytes << " bond_bytes_per_s=" << ups * bytes
        << " stream_triad_bytes_per_s=" << bw << " fraction_of_bandwidth=" << ups * bytes / bw << "\n"
        << std::flush;
  }
}

// Bond-updates per second: a granule of about 4,000 particles and 20,000 elastic-plastic bonds,
// the bond loop alone (no contacts), particles vibrating slightly. The granule's state (3 MB) stays
// in cache; `bond_copies` copies of it side by side (50: a million bonds, 140 MB) do not, and
// measure the bond loop against the memory bandwidth.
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
  // The bandwidth once per thread count, shared by both sets.
  std::vector<double> triad;
  for (int nt : threads) {
    omp_set_num_threads(nt);
    triad.push_back(measure_memory_bandwidth().triad_bytes_per_s);
  }
  time_bonds(s, "granule", o.steps, o.repeats, threads, triad, out);
  if (o.bond_copies < 2) return;

  System big;
  big.materials = s.materials;
  big.bond_materials = s.bond_materials;
  big.dt = s.dt;
  const int np = int(s.p.size());
  for (int c = 0; c < o.bond_copies; ++c) {
    const Vec3 shift{600e-6 * (c % 8), 600e-6 * ((c / 8) % 8), 600e-6 * (c / 64)};
    for (int i = 0; i < np; ++i) {
      big.p.add(s.p.x[i] + shift, s.p.r[i], 2600, 0, s.p.v[i]);
      big.p.w.back() = s.p.w[i];
    }
    for (std::size_t k = 0; k < s.bonds.size(); ++k)
      big.bonds.add(s.bonds.i[k] + c * np, s.bonds.j[k] + c * np, s.bonds.diameter[k], s.bonds.length0[k]);
  }
  big.p.shrink_to_fit();
  big.bonds.shrink_to_fit();
  // The same number of bond updates per repeat as the granule's.
  const long steps = std::max(10L, o.steps / o.bond_copies);
  time_bonds(big, "copies", steps, o.repeats, threads, triad, out);
}

int run_benchmark(const BenchOptions& o, std::ostream& out) {
  std::vector<int> threads = o.thread_counts;
  if (threads.empty()) {
    threads.push_back(1);
    if (omp_get_num_procs() > 1) threads.push_back(omp_get_num_procs());
  }
  if (o.what == "stream" || o.what == "all") {
    for (int nt : threads) {
      omp_set_num_threads(nt);
      const BandwidthResult bw = measure_memory_bandwidth();
      out << "stream threads=" << nt << " copy_bytes_per_s=" << bw.copy_bytes_per_s
          << " triad_bytes_per_s=" << bw.triad_bytes_per_s << " (3 arrays of 80 MB, best of 7)\n" << std::flush;
    }
  }
  if (o.what == "stream") return 0;
  if (o.what == "bonds" || o.what == "all") bond_benchmark(o, threads, out);
  if (o.what == "bonds") return 0;
  System base;
  if (std::filesystem::exists(o.bed_cache)) {
    Particles bed;
    read_particle_csv(o.bed_cache, kDensity, 0, bed);
    // The die it was settled in: the rule's, unless the bed was settled in another die (an older
    // bench's fixed 12.5 mm), which its outermost sphere shows.
    double R = settle_die_radius(long(bed.size()));
    const double extent = bed_die_radius(bed);
    if (std::abs(extent - R) > 0.01 * R) R = extent;
    base = bench_system(R);
    base.p = std::move(bed);
    out << "bench: bed loaded from " << o.bed_cache << " (" << base.p.size() << " spheres, die radius " << R * 1e3
        << " mm)\n";
  } else {
    base = bench_system(settle_die_radius(o.particles));
    settle_bed(base, o.particles, out);
    base.p.v.assign(base.p.size(), Vec3{});
    base.p.w.assign(base.p.size(), Vec3{});
    if (std::filesystem::path(o.bed_cache).has_parent_path())
      std::filesystem::create_directories(std::filesystem::path(o.bed_cache).parent_path());
    write_particle_csv(o.bed_cache, base.p);
    out << "bench: bed saved to " << o.bed_cache << "\n";
  }
  const double die_area = std::numbers::pi * base.walls[0].radius * base.walls[0].radius;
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
            << s.walls.back().normal_force / die_area << " Pa at the end)\n";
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
