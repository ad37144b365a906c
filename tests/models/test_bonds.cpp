// Solid bonds against beam theory: axial (E A eps, yield, plastic strain, fracture), shear, bending
// and torsion stiffness, objectivity under rigid motion, an Euler-Bernoulli cantilever, and
// conservation laws for a free bonded cluster.
#include <numbers>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/engine/BondBatch.hpp"
#include "core/engine/BondKernel.hpp"
#include "models/BondKinematics.hpp"
#include "tests/TestSystems.hpp"

using namespace gp;
using namespace gp::test;

namespace {

constexpr double R = 1e-4, d = 1e-4, L0 = 2 * R;  // two touching spheres, bond half their diameter

BondMaterial bond_material() {
  BondMaterial m;
  m.name = "bond";
  m.young = 1e9;
  m.poisson = 0.3;
  m.yield_strength = 2e7;            // yield strain 0.02
  m.compression_yield_ratio = 2.0;
  m.fracture_strain_tension = 0.5;
  return m;
}

// A cubic lattice of nside^3 touching spheres, L0 apart, with a bond (at its rest length) between
// every pair closer than reach x L0: 1.01 bonds face neighbours, 1.8 face, edge and corner ones.
void bonded_lattice(System& s, int nside, double reach) {
  for (int a = 0; a < nside; ++a)
    for (int b = 0; b < nside; ++b)
      for (int c = 0; c < nside; ++c) s.p.add({a * L0, b * L0, c * L0}, R, 2500, 0);
  for (std::size_t i = 0; i < s.p.size(); ++i)
    for (std::size_t j = i + 1; j < s.p.size(); ++j) {
      const double l = norm(s.p.x[i] - s.p.x[j]);
      if (l < reach * L0) s.bonds.add(int(i), int(j), d, l);
    }
}

System bonded_pair(const BondMaterial& m) {
  Interaction ia;
  System s = one_material_system(glass(), ia);
  s.p.add({0, 0, 0}, R, 2500, 0);
  s.p.add({L0, 0, 0}, R, 2500, 0);
  s.bond_materials = {m};
  s.bonds.add(0, 1, d, L0);
  s.dt = 1e-9;
  return s;
}

// Moves particle 1 kinematically (position, velocity, spin) and evaluates the bond alone.
void drive(System& s, BondKernel& k, const Vec3& x1, const Vec3& v1, const Vec3& w1) {
  s.p.x[1] = x1;
  s.p.v[1] = v1;
  s.p.w[1] = w1;
  s.p.f.assign(2, Vec3{});
  s.p.t.assign(2, Vec3{});
  k.compute(s);
}

}  // namespace

TEST_CASE("Bond pulled at constant speed: E A eps, yield plateau, plastic unloading, fracture", "[bond][axial]") {
  const BondMaterial m = bond_material();
  System s = bonded_pair(m);
  auto k = make_bond_kernel("elastic_plastic");
  const double A = std::numbers::pi * d * d / 4;
  const double step_strain = 1e-5;  // per step, driven kinematically (the normal force has no rate term)
  const double vel = step_strain * L0 / s.dt;
  double eps = 0;
  auto pull_to = [&](double target) {
    const double sign = target > eps ? 1 : -1;
    while (sign * (target - eps) > 1e-12) {
      const double de = std::min(sign * (target - eps), step_strain);
      eps += sign * de;
      drive(s, *k, {L0 * (1 + eps), 0, 0}, {sign * vel, 0, 0}, {});
    }
  };
  pull_to(0.01);  // elastic
  CHECK(s.p.f[1].x == Approx(-m.young * A * 0.01).epsilon(1e-3));
  CHECK(s.p.f[0].x == Approx(m.young * A * 0.01).epsilon(1e-3));
  pull_to(0.05);  // beyond yield (0.02): the stress stays at sigma_y
  CHECK(s.p.f[0].x / A == Approx(m.yield_strength).epsilon(1e-6));
  CHECK(s.bonds.yielded[0] == 1);
  CHECK(s.bonds.plastic_strain[0] == Approx(0.05 - m.yield_strength / m.young).epsilon(1e-6));
  pull_to(0.04);  // unloading along E
  CHECK(s.p.f[0].x / A == Approx(m.yield_strength - m.young * 0.01).epsilon(1e-6));
  pull_to(0.03);  // zero stress at eps = plastic strain
  CHECK(std::fabs(s.p.f[0].x) / A < 1e-6 * m.yield_strength);
  pull_to(-0.05);  // compression yields at ratio * sigma_y
  CHECK(s.p.f[0].x / A == Approx(-m.compression_yield_ratio * m.yield_strength).epsilon(1e-6));
  CHECK(s.bonds.broken[0] == 0);
  pull_to(0.4999);
  CHECK(s.bonds.broken[0] == 0);
  pull_to(0.5001);  // breaks exactly at the fracture strain
  CHECK(s.bonds.broken[0] == 1);
  CHECK(norm(s.p.f[0]) == 0.0);
}

TEST_CASE("Shear, bending and torsion stiffness of a bond: G A/L0, E I/L0, G J/L0", "[bond][beam]") {
  BondMaterial m = bond_material();
  const double A = std::numbers::pi * d * d / 4, I = std::numbers::pi * std::pow(d, 4) / 64, J = 2 * I, G = m.shear();
  for (const std::string model : {"elastic", "elastic_plastic"}) {
    INFO(model);
    {  // shear: move particle 1 sideways by delta (tiny, so the bond direction barely turns)
      System s = bonded_pair(m);
      auto k = make_bond_kernel(model);
      const double delta = 1e-7 * L0, v = 1e-3;
      const int n = int(std::round(delta / (v * s.dt)));
      for (int q = 1; q <= n; ++q) drive(s, *k, {L0, v * s.dt * q, 0}, {0, v, 0}, {});
      CHECK(s.p.f[1].y == Approx(-G * A / L0 * delta).epsilon(1e-3));
      // The shear force's moment about the bond centre: (c/2) x Ft on both particles.
      CHECK(s.p.t[0].z == Approx(0.5 * L0 * G * A / L0 * delta).epsilon(1e-3));
    }
    {  // bending: rotate particle 1 about y by theta
      System s = bonded_pair(m);
      auto k = make_bond_kernel(model);
      const double w = 1.0, theta = 1e-6;
      const int n = int(std::round(theta / (w * s.dt)));
      for (int q = 1; q <= n; ++q) drive(s, *k, {L0, 0, 0}, {0, 0, 0}, {0, w, 0});
      // moment on particle 1 opposes its rotation; the shear from the spin adds a lever moment too,
      // so compare the stored bending moment with beam theory.
      CHECK(-s.bonds.bending[0].y == Approx(-m.young * I / L0 * theta).epsilon(1e-3));
    }
    {  // torsion: rotate particle 1 about the bond axis by theta
      System s = bonded_pair(m);
      auto k = make_bond_kernel(model);
      const double w = 1.0, theta = 1e-6;
      const int n = int(std::round(theta / (w * s.dt)));
      for (int q = 1; q <= n; ++q) drive(s, *k, {L0, 0, 0}, {0, 0, 0}, {w, 0, 0});
      CHECK(s.p.t[1].x == Approx(-G * J / L0 * theta).epsilon(1e-3));
      CHECK(s.p.t[0].x == Approx(G * J / L0 * theta).epsilon(1e-3));
    }
  }
}

TEST_CASE("Bending and torsion yield: elastic slope E I/L0 and G J/L0 up to the outer-fibre yield, a plateau, elastic unloading",
          "[bond][beam][yield]") {
  // Perfect plasticity of the moments: |Mb| d/(2I) <= sigma_b and |Mt| d/(2J) <= tau_t at every
  // step, the elastic beam slopes below, and on reversal the moment falls along the elastic slope
  // from the cap (the plastic rotation is kept), as the tangential cap does for the shear force.
  BondMaterial m = bond_material();
  m.bending_yield = 1e5;
  m.torsion_yield = 6e4;
  const double I = std::numbers::pi * std::pow(d, 4) / 64, J = 2 * I, G = m.shear();
  const double Mb_cap = m.bending_yield * 2 * I / d, Mt_cap = m.torsion_yield * 2 * J / d;
  const double kb = m.young * I / L0, kt = G * J / L0;  // N m per rad
  struct Mode { const char* name; Vec3 axis; double k, cap; };
  for (const Mode mode : {Mode{"bending", {0, 1, 0}, kb, Mb_cap}, Mode{"torsion", {1, 0, 0}, kt, Mt_cap}}) {
    INFO(mode.name);
    System s = bonded_pair(m);
    auto k = make_bond_kernel("elastic_plastic");
    const double w = 1e3, dtheta = w * s.dt;  // 1e-6 rad per step
    const double theta_y = mode.cap / mode.k;
    const bool bending = mode.axis.y != 0;
    auto moment = [&] { return norm(bending ? s.bonds.bending[0] : s.bonds.torsion[0]); };
    double theta = 0, worst_excess = 0;
    auto turn = [&](int steps, double sign) {
      for (int q = 0; q < steps; ++q) {
        theta += sign * dtheta;
        drive(s, *k, {L0, 0, 0}, {0, 0, 0}, mode.axis * (sign * w));
        worst_excess = std::max(worst_excess, moment() / mode.cap - 1);
      }
    };
    const int to_half = int(std::round(0.5 * theta_y / dtheta));
    turn(to_half, 1);  // elastic: below the cap
    CHECK(moment() == Approx(mode.k * theta).epsilon(2e-3));
    CHECK(s.bonds.yielded[0] == 0);
    turn(3 * to_half, 1);  // to twice the yield rotation: on the plateau
    CHECK(moment() == Approx(mode.cap).epsilon(1e-9));
    CHECK(s.bonds.yielded[0] == 1);
    turn(to_half, -1);  // back by half the yield rotation: elastic unloading from the cap
    CHECK(moment() == Approx(mode.cap - mode.k * 0.5 * theta_y).epsilon(5e-3));
    CHECK(worst_excess <= 1e-12);
    if (!bending) CHECK(std::abs(s.p.t[1].x) == Approx(mode.cap - mode.k * 0.5 * theta_y).epsilon(5e-3));
    CHECK(s.bonds.broken[0] == 0);
  }
}

TEST_CASE("Rigid rotation and translation of a loaded bond produce no change of force (objectivity)", "[bond][objectivity]") {
  const BondMaterial m = bond_material();
  System s = bonded_pair(m);
  auto k = make_bond_kernel("elastic");
  // Load the bond in all four modes: stretch it, shear it, twist it about its axis (x) and bend it
  // (a turn about z), each a little.
  const double turn = 1e-3 / (100 * s.dt);  // rad/s: 1e-3 rad in 100 steps
  for (int q = 1; q <= 100; ++q)
    drive(s, *k, {L0 * (1 + 1e-5 * q / 100), 1e-6 * L0 * q / 100, 0}, {1e-5 * L0 / (100 * s.dt), 1e-6 * L0 / (100 * s.dt), 0},
          {turn, 0, turn});
  s.p.w[0] = {0, 0, 0};
  const Vec3 x0 = s.p.x[0], x1 = s.p.x[1];
  const double f0 = norm(s.p.f[0]), t0 = norm(s.p.t[0]), tan0 = norm(s.bonds.tangential[0]);
  const double tor0 = norm(s.bonds.torsion[0]), bend0 = norm(s.bonds.bending[0]);
  const double cos_f0 = dot(s.p.f[0], x1 - x0) / (norm(s.p.f[0]) * norm(x1 - x0));
  const Vec3 F0 = s.p.f[0], T0 = s.p.t[0], tan_v0 = s.bonds.tangential[0], tor_v0 = s.bonds.torsion[0], bend_v0 = s.bonds.bending[0];
  INFO("before the rotation: force " << f0 << " N, shear displacement " << tan0 << " m, torsion " << tor0 << " N m, bending "
                                     << bend0 << " N m, torque " << t0 << " N m");
  // Every mode carries load (G J/L0 and E I/L0 times 1e-3 rad: about 1e-9 N m here).
  REQUIRE(dot(s.p.f[0], Vec3{1, 0, 0}) > 0);
  REQUIRE(tan0 > 0.5e-6 * L0);
  REQUIRE(tor0 > 1e-10);
  REQUIRE(bend0 > 1e-10);
  // Rotate the pair rigidly about an oblique axis through particle 0 for 20,000 steps, then
  // translate it: force magnitudes stay, and the force turns with the pair.
  const Vec3 axis = Vec3{1, 2, 3} / std::sqrt(14.0);
  const double Om = 2e5;  // rad/s: 20,000 steps of 1e-9 s turn the pair by 4 rad
  double worst_f = 0, worst_t = 0;
  for (int q = 1; q <= 20000; ++q) {
    const double th = Om * s.dt * q;
    const Vec3 r = rotate_about(x1 - x0, axis, th);
    s.p.x[0] = x0;
    s.p.v[0] = {};
    s.p.w[0] = axis * Om;
    drive(s, *k, x0 + r, cross(axis * Om, r), axis * Om);
    worst_f = std::max(worst_f, std::fabs(norm(s.p.f[0]) - f0));
    worst_t = std::max(worst_t, std::fabs(norm(s.p.t[0]) - t0));
  }
  const Vec3 n = (s.p.x[1] - s.p.x[0]) / norm(s.p.x[1] - s.p.x[0]);
  const double dtan = std::fabs(norm(s.bonds.tangential[0]) / tan0 - 1), dtor = std::fabs(norm(s.bonds.torsion[0]) / tor0 - 1),
               dbend = std::fabs(norm(s.bonds.bending[0]) / bend0 - 1);
  const double off_axis = std::fabs(std::fabs(dot(s.bonds.torsion[0], n)) / tor0 - 1),
               bend_along = std::fabs(dot(s.bonds.bending[0], n)) / bend0, tan_along = std::fabs(dot(s.bonds.tangential[0], n)) / tan0;
  INFO("after 4 rad: relative change of |F| " << worst_f / f0 << ", |T| " << worst_t / t0 << ", shear " << dtan << ", torsion "
                                             << dtor << ", bending " << dbend << "; torsion off the axis " << off_axis
                                             << ", bending and shear along it " << bend_along << ", " << tan_along);
  // In the pair's own frame nothing changed: each vector is its value before, turned with the pair
  // (measured: within 3.3e-9 after 20,000 turns of 2e-4 rad).
  const double th = Om * s.dt * 20000;
  auto turned = [&](const Vec3& now, const Vec3& before) { return norm(now - rotate_about(before, axis, th)) / norm(before); };
  const double dF = turned(s.p.f[0], F0), dT = turned(s.p.t[0], T0), dtan_v = turned(s.bonds.tangential[0], tan_v0),
               dtor_v = turned(s.bonds.torsion[0], tor_v0), dbend_v = turned(s.bonds.bending[0], bend_v0);
  INFO("turned with the pair, within: force " << dF << ", torque " << dT << ", shear " << dtan_v << ", torsion " << dtor_v
                                              << ", bending " << dbend_v);
  CHECK(dF < 2e-8);
  CHECK(dT < 2e-8);
  CHECK(dtan_v < 2e-8);
  CHECK(dtor_v < 2e-8);
  CHECK(dbend_v < 2e-8);
  // Measured: 7e-13 or less, the torsion 2e-12.
  CHECK(worst_f < 1e-11 * f0);
  CHECK(worst_t < 1e-11 * t0);
  CHECK(dtan < 1e-11);
  CHECK(dtor < 1e-11);
  CHECK(dbend < 1e-11);
  // The force on 0 makes the angle with the (rotated) bond it made before the rotation; the
  // torsion moment lies along it, the bending moment and the shear across it.
  CHECK(dot(s.p.f[0], n) / norm(s.p.f[0]) == Approx(cos_f0).epsilon(1e-9));
  CHECK(off_axis < 1e-11);
  CHECK(bend_along < 1e-11);
  CHECK(tan_along < 1e-11);
  // Rigid translation.
  const Vec3 shift{1e-3, -2e-3, 5e-4}, x0b = s.p.x[0], x1b = s.p.x[1];
  const double fb = norm(s.p.f[0]);
  for (int q = 1; q <= 1000; ++q) {
    s.p.x[0] = x0b + shift * (q / 1000.0);
    s.p.v[0] = shift / (1000 * s.dt);
    s.p.w[0] = {};
    drive(s, *k, x1b + shift * (q / 1000.0), shift / (1000 * s.dt), {});
  }
  CHECK(norm(s.p.f[0]) == Approx(fb).epsilon(1e-9));
}

TEST_CASE("Cantilever chain of bonded spheres: tip deflection within 0.2 % of P L^3 / (3 E I)", "[bond][cantilever]") {
  BondMaterial m = bond_material();
  m.young = 1e8;
  const int n = 21;
  Interaction ia;
  System s = one_material_system(Material{"p", 2500, 1e8, 0.3}, ia);
  for (int q = 0; q < n; ++q) s.p.add({q * L0, 0, 0}, R, 2500, 0);
  s.bond_materials = {m};
  for (int q = 0; q + 1 < n; ++q) s.bonds.add(q, q + 1, d, L0);
  s.p.inv_m[0] = 0;  // clamped end: neither moves nor turns
  s.p.inv_inertia[0] = 0;
  auto k = make_bond_kernel("elastic");
  const double I = std::numbers::pi * std::pow(d, 4) / 64, L = (n - 1) * L0;
  const double P = 1e-9;  // small load: small deflection
  const double expect = P * L * L * L / (3 * m.young * I);
  const BondTimeSteps ts = bond_time_steps(s);
  s.dt = 0.2 * std::min(ts.axial, ts.rotational);
  // Dynamic relaxation: viscous damping at about twice the first bending frequency
  // (3.516 sqrt(E I / (mu L^4)), mu = mass per length), integrated until static.
  const double mu_len = s.p.m[1] / L0;
  const double c = 2 * 3.516 * std::sqrt(m.young * I / (mu_len * std::pow(L, 4)));
  s.search.skin = 0.1 * R;
  rebuild_neighbors(s);
  for (int step = 0; step < 100000; ++step) {
    kick_drift(s);
    s.p.f.assign(n, Vec3{});
    s.p.t.assign(n, Vec3{});
    k->compute(s);
    s.p.f[n - 1].y -= P;
    for (int q = 1; q < n; ++q) {
      s.p.f[q] -= s.p.v[q] * (c * s.p.m[q]);
      s.p.t[q] -= s.p.w[q] * (c / s.p.inv_inertia[q]);
    }
    kick(s);
  }
  INFO("tip deflection " << -s.p.x[n - 1].y << " m, Euler-Bernoulli " << expect << " m");
  CHECK(-s.p.x[n - 1].y == Approx(expect).epsilon(2e-3));  // measured: 3.2e-4 short
}

TEST_CASE("A free bonded cluster conserves momentum, angular momentum and energy, its bonded pairs also touching", "[bond][conservation]") {
  BondMaterial m = bond_material();
  m.yield_strength = BondMaterial::kNever;  // elastic
  Interaction ia;
  ia.restitution = 1.0;
  ia.sliding_friction = 0.0;
  System s = one_material_system(Material{"p", 2500, 1e9, 0.3}, ia);
  s.bond_materials = {m};
  bonded_lattice(s, 4, 1.01);
  std::mt19937_64 g(9);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    s.p.v[i] = {0.01 * u(g), 0.01 * u(g), 0.01 * u(g)};
    s.p.w[i] = {50 * u(g), 50 * u(g), 50 * u(g)};
  }
  auto ck = kernel(s);
  auto bk = make_bond_kernel("elastic");
  const BondTimeSteps ts = bond_time_steps(s);
  // 0.025 of the bond step: the energy error of the explicit integrator is second order in dt
  // (measured: 0.26 % at 0.05, below 0.1 % at 0.025 over the same 40,000 x 0.025 steps).
  s.dt = 0.025 * std::min(ts.axial, ts.rotational);
  start(s, *ck, 0.2 * R);
  bk->compute(s);
  auto momentum = [&] {
    Vec3 P{}, Lm{};
    for (std::size_t i = 0; i < s.p.size(); ++i) {
      P += s.p.v[i] * s.p.m[i];
      Lm += cross(s.p.x[i], s.p.v[i] * s.p.m[i]) + s.p.w[i] / s.p.inv_inertia[i];
    }
    return std::pair{P, Lm};
  };
  // The spheres touch at the lattice spacing, so compressed bonds also overlap them: the contacts
  // between bonded particles (frictionless, undamped here) store energy too.
  REQUIRE(s.contact_between_bonded);
  auto energy = [&] { return kinetic_energy(s) + bk->bond_energy(s) + ck->contact_energy(s); };
  const auto [P0, L0m] = momentum();
  const double e0 = energy();
  for (int q = 0; q < 40000; ++q) step(s, *ck, bk.get());
  const auto [P1, L1m] = momentum();
  const double scaleP = 0.01 * 64 * s.p.m[0], scaleL = norm(L0m);
  CHECK(norm(P1 - P0) < 1e-10 * scaleP);
  CHECK(norm(L1m - L0m) < 1e-8 * scaleL);
  INFO("energy " << e0 << " -> " << energy());
  CHECK(energy() == Approx(e0).epsilon(1e-3));
  CHECK(s.bonds_broken == 0);
}

// Many bonds per particle: a lattice cluster with face, edge and corner neighbours bonded (up to 26
// bonds a particle, as in a porcelain granule's 15). The bond step bounds the cluster's highest
// frequency over all of a particle's bonds together: just below it the explicit integrator stays
// stable, while the old estimate from the stiffest single bond, 2 sqrt(m / Kb), is unstable.
TEST_CASE("Bond time step of a densely bonded cluster: stable just below it, the single-bond estimate blows up", "[bond][timestep]") {
  BondMaterial m = bond_material();
  m.yield_strength = BondMaterial::kNever;
  m.young = 1e12;  // bonds far stiffer than the contacts: the bond step is the limit
  Interaction ia;
  ia.restitution = 1.0;
  ia.sliding_friction = 0.0;
  auto cluster = [&] {
    System s = one_material_system(Material{"p", 2500, 1e8, 0.3}, ia);
    s.bond_materials = {m};
    bonded_lattice(s, 4, 1.8);
    std::mt19937_64 g(4);
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t i = 0; i < s.p.size(); ++i) s.p.v[i] = {1e-3 * u(g), 1e-3 * u(g), 1e-3 * u(g)};
    return s;
  };
  auto grows = [&](double dt_over_limit, bool single_bond_estimate) {
    System s = cluster();
    auto ck = kernel(s);
    auto bk = make_bond_kernel("elastic");
    const BondTimeSteps ts = bond_time_steps(s);
    double limit = std::min(ts.axial, ts.rotational);
    if (single_bond_estimate) {  // 2 sqrt(m / Kb) of one bond, as before
      const BondGeometry geo = BondGeometry::of(d, L0);
      limit = 2 * std::sqrt(s.p.m[0] / (std::max(m.young, m.shear()) * geo.A / geo.L0));
    }
    s.dt = dt_over_limit * limit;
    start(s, *ck, 0.2 * R);
    bk->compute(s);
    const double e0 = kinetic_energy(s) + bk->bond_energy(s);
    double worst = e0;
    for (int q = 0; q < 4000 && std::isfinite(worst) && worst < 1e6 * e0; ++q) {
      step(s, *ck, bk.get());
      worst = std::max(worst, kinetic_energy(s) + bk->bond_energy(s));
    }
    return worst / e0;
  };
  const BondTimeSteps ts = [&] { System s = cluster(); return bond_time_steps(s); }();
  INFO("bond step (all bonds) " << ts.axial << " s axial, " << ts.rotational << " s rotational");
  CHECK(grows(0.9, false) < 1.1);   // below the new limit: the energy stays
  CHECK(!(grows(0.9, true) < 10));  // at 0.9 of the old single-bond limit: it blows up
  CHECK(!(grows(4.0, false) < 10)); // and the new bound is not over-cautious by 4x
}

TEST_CASE("With contacts between bonded particles off, a bonded pair exchanges no contact force, a broken bond becomes a contact at once",
          "[bond][contact]") {
  // Two spheres overlapping by 10 % of a radius, held by a bond at that length (no bond force).
  // (With contact_between_bonded on, the default, see tests/models/test_bonded_contacts.cpp.)
  BondMaterial m = bond_material();
  m.fracture_strain_tension = 1e-3;
  Interaction ia;
  ia.restitution = 0.5;
  ia.sliding_friction = 0.5;
  System s = one_material_system(Material{"p", 2500, 1e8, 0.3}, ia);
  const double l0 = 1.9 * R;
  s.p.add({0, 0, 0}, R, 2500, 0);
  s.p.add({l0, 0, 0}, R, 2500, 0);
  s.bond_materials = {m};
  s.bonds.add(0, 1, d, l0);
  s.contact_between_bonded = false;
  auto ck = kernel(s);
  auto bk = make_bond_kernel("elastic_plastic");
  s.dt = 1e-9;
  start(s, *ck, 0.2 * R);
  bk->compute(s);
  CHECK(norm(s.p.f[0]) < 1e-12);  // overlapping, but bonded: no contact force, and the bond is unstrained
  CHECK(ck->contact_energy(s) == 0.0);  // nor contact energy (the energy balance counts the bond's instead)
  // Pull them apart fast enough to break the bond within a few steps: the contact pushes back at once.
  s.p.v[0] = {-2.0, 0, 0};
  s.p.v[1] = {2.0, 0, 0};
  int q = 0;
  for (; q < 200 && !s.bonds.broken[0]; ++q) step(s, *ck, bk.get());
  REQUIRE(s.bonds.broken[0] == 1);
  CHECK(norm(s.p.f[1]) == 0.0);  // the step it breaks it carries nothing, and the contact was skipped
  // The next force evaluation (no neighbour rebuild in between) already sees the contact: the
  // spheres still overlap, so 1 is pushed away from 0.
  const long rebuilds = s.search.rebuilds;
  step(s, *ck, bk.get());
  CHECK(s.search.rebuilds == rebuilds);
  CHECK(norm(s.p.x[1] - s.p.x[0]) < 2 * R);
  CHECK(s.p.f[1].x > 0);
  CHECK(ck->contact_energy(s) > 0);  // the broken pair's overlap now stores contact energy
}

namespace {
// The bond's turn from direction a to b (smallest rotation, its axis normalised), then the spin t about
// b, as one rotation matrix: the oracle's own form of what carry_bond_vectors does.
Rotation oracle_bond_rotation(const Vec3& a, const Vec3& b, double t) {
  const Vec3 axis = cross(a, b);
  const double s = norm(axis), c = dot(a, b);
  const Rotation turn = s < 1e-300 ? Rotation::about(Vec3{1, 0, 0}, 1.0, 0.0) : Rotation::about(axis / s, c, s);
  return turn.then(Rotation::about(b, std::cos(t), std::sin(t)));
}

// The scalar bond update written out once more, independently of the kernel's batch: the oracle of
// the test below (kinematics, the rotation of the stored vectors with the bond, then the model).
template <class Model>
void reference_update(System& s, std::vector<Vec3>& f, std::vector<Vec3>& t) {
  BondList& b = s.bonds;
  f.assign(s.p.size(), Vec3{});
  t.assign(s.p.size(), Vec3{});
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.broken[k]) continue;
    const int i = b.i[k], j = b.j[k];
    const BondKinematics kin = bond_kinematics(s.p.x[i], s.p.x[j], s.p.v[i], s.p.v[j], s.p.w[i], s.p.w[j], b.length0[k]);
    if (norm2(b.normal[k]) > 0) {
      const Rotation rot = oracle_bond_rotation(b.normal[k], kin.n, 0.5 * dot(s.p.w[i] + s.p.w[j], kin.n) * s.dt);
      b.tangential[k] = rot(b.tangential[k]);
      b.torsion[k] = rot(b.torsion[k]);
      b.bending[k] = rot(b.bending[k]);
      b.tangential[k] -= kin.n * dot(b.tangential[k], kin.n);
      b.bending[k] -= kin.n * dot(b.bending[k], kin.n);
      b.torsion[k] = kin.n * dot(b.torsion[k], kin.n);
    }
    b.normal[k] = kin.n;
    const BondResult r = Model::update(s.bond_materials[b.material[k]], BondGeometry::of(b.diameter[k], b.length0[k]), kin,
                                       BondState{b.tangential[k], b.torsion[k], b.bending[k], b.plastic_strain[k]}, s.dt);
    if (r.yielded) b.yielded[k] = 1;
    if (r.broken) { b.broken[k] = 1; continue; }
    f[i] += r.force_i;
    f[j] -= r.force_i;
    t[i] += r.torque_i;
    t[j] += r.torque_j;
  }
}
}  // namespace

TEST_CASE("The vectorised bond batch gives the scalar update's forces and state, fast-spinning lanes included",
          "[bond][batch]") {
  // 216 spheres with 1,700 bonds (13 batches and a partial one), two bond materials, displaced and
  // spinning at random: strains of up to 3 % (past the yield strain 2 %: plastic flow in tension and
  // compression), a tangential cap low enough to act, some bonds broken already, and ten spheres
  // spinning so fast that their bonds turn by up to 1 rad per step (the scalar path's cos/sin).
  Interaction ia;
  System s = one_material_system(glass(), ia);
  bonded_lattice(s, 6, 1.8);
  BondMaterial soft = bond_material();
  soft.tangential_yield = 5e6;
  soft.bending_yield = 2e6;  // low enough that some lanes' moments are capped (checked below)
  soft.torsion_yield = 2e6;
  BondMaterial stiff = bond_material();
  stiff.young = 3e9;
  stiff.yield_strength = 4e7;
  stiff.fracture_strain_tension = 0.025;  // some bonds break on the way
  s.bond_materials = {soft, stiff};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t k = 0; k < s.bonds.size(); ++k) {
    s.bonds.material[k] = int(k % 3 == 0);
    if (k % 97 == 5) s.bonds.broken[k] = 1;
  }
  s.dt = 1e-8;
  std::vector<int> fast;
  for (int q = 0; q < 10; ++q) fast.push_back(int(rng() % s.p.size()));
  auto randomise = [&](double strain) {
    for (std::size_t i = 0; i < s.p.size(); ++i) {
      s.p.x[i] += Vec3{u(rng), u(rng), u(rng)} * (strain * L0);
      s.p.v[i] = Vec3{u(rng), u(rng), u(rng)} * 0.1;
      s.p.w[i] = Vec3{u(rng), u(rng), u(rng)} * 1e3;
    }
    for (int i : fast) s.p.w[i] = Vec3{u(rng), u(rng), u(rng)} * 1e8;  // up to 1 rad per step: the Taylor series is 1e-5 off
  };
  auto k = make_bond_kernel("elastic_plastic");
  System r = s;
  std::vector<Vec3> fr, tr;
  int slow_lanes = 0;
  for (int step = 0; step < 4; ++step) {  // from the first call (no stored direction) to loaded bonds
    randomise(0.012);
    r.p = s.p;
    s.p.f.assign(s.p.size(), Vec3{});
    s.p.t.assign(s.p.size(), Vec3{});
    k->compute(s);
    reference_update<ElasticPlasticBond>(r, fr, tr);
    for (std::size_t b = 0; b < s.bonds.size(); ++b) {
      const int i = s.bonds.i[b], j = s.bonds.j[b];
      if (std::abs(0.5 * dot(s.p.w[i] + s.p.w[j], s.bonds.normal[b]) * s.dt) >= kSpinTaylorLimit) ++slow_lanes;
    }
    // Same operations in the same order in each lane; the compiler may fuse multiply-adds differently
    // in vector code, so equal to round-off (the yield, cap and break decisions exactly).
    auto close = [](const Vec3& x, const Vec3& y, double scale) { return norm(x - y) <= 1e-12 * scale; };
    double fscale = 0, tscale = 0;
    for (std::size_t i = 0; i < s.p.size(); ++i) { fscale = std::max(fscale, norm(fr[i])); tscale = std::max(tscale, norm(tr[i])); }
    int mismatched = 0;
    for (std::size_t i = 0; i < s.p.size(); ++i)
      if (!close(s.p.f[i], fr[i], fscale) || !close(s.p.t[i], tr[i], tscale)) ++mismatched;
    for (std::size_t b = 0; b < s.bonds.size(); ++b)
      if (s.bonds.broken[b] != r.bonds.broken[b] || s.bonds.yielded[b] != r.bonds.yielded[b] ||
          std::abs(s.bonds.plastic_strain[b] - r.bonds.plastic_strain[b]) > 1e-15 ||
          !close(s.bonds.tangential[b], r.bonds.tangential[b], norm(r.bonds.tangential[b]) + 1e-30) ||
          !close(s.bonds.torsion[b], r.bonds.torsion[b], norm(r.bonds.torsion[b]) + 1e-30) ||
          !close(s.bonds.bending[b], r.bonds.bending[b], norm(r.bonds.bending[b]) + 1e-30) ||
          !close(s.bonds.normal[b], r.bonds.normal[b], 1.0))
        ++mismatched;
    double worst = 0;
    for (std::size_t i = 0; i < s.p.size(); ++i) worst = std::max(worst, norm(s.p.f[i] - fr[i]) / fscale);
    INFO("step " << step << ", largest force difference " << worst << " of the largest force");
    CHECK(mismatched == 0);
  }
  int yielded = 0, broken = 0;
  for (std::size_t b = 0; b < s.bonds.size(); ++b) { yielded += s.bonds.yielded[b]; broken += s.bonds.broken[b]; }
  CHECK(s.bonds.size() > 5 * BondBatch::kSize);
  CHECK(slow_lanes > 0);  // the cos/sin path was taken
  CHECK(yielded > 50);    // plasticity and the cap acted
  CHECK(broken > 20);     // and bonds broke (beyond the 18 broken beforehand)
  // The moment caps acted in the batch: some soft bonds sit on their bending or torsion cap.
  int on_bending_cap = 0, on_torsion_cap = 0;
  const BondGeometry g = BondGeometry::of(d, L0);
  for (std::size_t b = 0; b < s.bonds.size(); ++b) {
    if (s.bonds.broken[b] || s.bonds.material[b] != 0) continue;
    on_bending_cap += std::abs(norm(s.bonds.bending[b]) * g.d / (2 * g.I) / soft.bending_yield - 1) < 1e-9;
    on_torsion_cap += std::abs(norm(s.bonds.torsion[b]) * g.d / (2 * g.J) / soft.torsion_yield - 1) < 1e-9;
  }
  INFO(on_bending_cap << " bonds on the bending cap, " << on_torsion_cap << " on the torsion cap");
  CHECK(on_bending_cap > 10);
  CHECK(on_torsion_cap > 10);
}
