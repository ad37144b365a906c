// Bond generator: gap windows on lattices, bond geometry, connectivity, and the cell search against
// brute force.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "generators/BondGenerator.hpp"
#include "generators/GranulePacking.hpp"

using namespace gp;

namespace {
// n^3 simple cubic lattice of equal spheres of radius r with centre spacing a, corner at `origin`.
void cubic_lattice(Particles& p, int n, double r, double a, Vec3 origin = {}) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.add(origin + Vec3{i * a, j * a, k * a}, r, 2600, 0);
}

// Bonds per particle from a bond list.
std::vector<int> coordination(const BondList& b, std::size_t n) {
  std::vector<int> c(n, 0);
  for (std::size_t k = 0; k < b.size(); ++k) { ++c[b.i[k]]; ++c[b.j[k]]; }
  return c;
}
}  // namespace

TEST_CASE("Touching cubic lattice with a small gap window: 6 bonds inside, connected", "[bonds]") {
  const int n = 6;
  const double r = 1e-5;
  Particles p;
  cubic_lattice(p, n, r, 2 * r);
  BondSpec s;
  s.max_gap = 0.01;  // fraction of the smaller diameter: face neighbours only (edge ones are at 0.41)
  s.require_connected = true;
  BondList b;
  const auto rep = generate_bonds(p, s, b);
  CHECK(rep.bonds == 3L * n * n * (n - 1));
  CHECK(long(b.size()) == rep.bonds);
  CHECK(rep.connected);
  CHECK(rep.components == 1);
  CHECK(rep.largest_component == n * n * n);
  CHECK(rep.bonds_per_particle_min == 3);  // corners
  CHECK(rep.bonds_per_particle_max == 6);
  CHECK(rep.bonds_per_particle_mean == Approx(2.0 * 3 * n * n * (n - 1) / (n * n * n)));
  const auto c = coordination(b, p.size());
  for (int i = 1; i < n - 1; ++i)
    for (int j = 1; j < n - 1; ++j)
      for (int k = 1; k < n - 1; ++k) CHECK(c[(i * n + j) * n + k] == 6);
  CHECK(rep.length0_ratio.min == Approx(1.0).epsilon(1e-12));
  CHECK(rep.length0_ratio.max == Approx(1.0).epsilon(1e-12));
  long hist = 0;
  for (long h : rep.ratio_histogram) hist += h;
  CHECK(hist == rep.bonds);
}

TEST_CASE("The 80 % reading: gap up to 0.8 smaller diameter bonds face, edge and corner neighbours", "[bonds]") {
  // Centre distances on a touching lattice: 2r (gap 0), 2.83r (gap 0.41 d), 3.46r (gap 0.73 d), 4r (gap 1 d).
  Particles p;
  cubic_lattice(p, 5, 1e-5, 2e-5);
  BondList b;
  const auto rep = generate_bonds(p, BondSpec{}, b);  // defaults: max_gap = 0.8 of the smaller diameter
  const auto c = coordination(b, p.size());
  CHECK(c[(2 * 5 + 2) * 5 + 2] == 26);  // the centre particle
  CHECK(rep.bonds_per_particle_max == 26);
  CHECK(rep.length0.max == Approx(2e-5 * std::sqrt(3.0)).epsilon(1e-12));
}

TEST_CASE("A gap window that excludes the lattice spacing gives no bonds", "[bonds]") {
  const double r = 1e-5, a = 2.2 * r;  // gap 0.2 r = 0.1 d, diagonal gap 0.56 d
  Particles p;
  cubic_lattice(p, 4, r, a);
  BondList b;
  BondSpec s;
  s.max_gap = 0.05;
  auto rep = generate_bonds(p, s, b);
  CHECK(rep.bonds == 0);
  CHECK(b.size() == 0);
  CHECK(rep.isolated == 64);
  CHECK(rep.components == 64);
  CHECK_FALSE(rep.connected);
  s.min_gap = 0.2;  // a window [0.2, 0.3] d lies between the face (0.1) and edge (0.56) gaps
  s.max_gap = 0.3;
  CHECK(generate_bonds(p, s, b).bonds == 0);
  // Absolute units: the same window in metres, then one that holds the face gap 2e-6 m.
  s.gap_unit = BondSpec::GapUnit::Absolute;
  s.min_gap = 4e-6;
  s.max_gap = 6e-6;
  CHECK(generate_bonds(p, s, b).bonds == 0);
  s.min_gap = 1.9e-6;
  s.max_gap = 2.1e-6;
  rep = generate_bonds(p, s, b);
  CHECK(rep.bonds == 3L * 4 * 4 * 3);
  CHECK(rep.connected);
}

TEST_CASE("Bond diameter and L0 as defined, for unequal spheres", "[bonds]") {
  Particles p;
  p.add({0, 0, 0}, 1e-5, 2600, 0);
  p.add({3.1e-5, 0, 0}, 2e-5, 2600, 0);  // gap 1e-6 m = 0.05 of the smaller diameter 2e-5 m
  BondSpec s;
  s.diameter_fraction = 0.6;
  s.material = 3;
  s.max_gap = 0.06;
  BondList b;
  REQUIRE(generate_bonds(p, s, b).bonds == 1);
  CHECK(b.i[0] == 0);
  CHECK(b.j[0] == 1);
  CHECK(b.diameter[0] == 0.6 * 2e-5);
  CHECK(b.length0[0] == norm(p.x[1] - p.x[0]));
  CHECK(b.length0[0] == Approx(3.1e-5).epsilon(1e-15));
  CHECK(b.material[0] == 3);
  s.max_gap = 0.04;
  BondList none;
  CHECK(generate_bonds(p, s, none).bonds == 0);
}

TEST_CASE("require_connected throws for two separated clusters and leaves the bond list untouched", "[bonds]") {
  const double r = 1e-5;
  Particles p;
  cubic_lattice(p, 3, r, 2 * r);
  cubic_lattice(p, 3, r, 2 * r, {20 * r, 0, 0});
  BondSpec s;
  s.max_gap = 0.01;
  BondList b;
  const auto rep = generate_bonds(p, s, b);
  CHECK(rep.components == 2);
  CHECK(rep.largest_component == 27);
  CHECK(rep.component_sizes == std::vector<long>{27, 27});
  s.require_connected = true;
  BondList b2;
  CHECK_THROWS_WITH(generate_bonds(p, s, b2), Catch::Contains("2 components") && Catch::Contains("raise max_gap"));
  CHECK(b2.size() == 0);
  // Bonding one cluster only (the particle range) is connected.
  s.first = 27;
  s.last = 54;
  const auto one = generate_bonds(p, s, b2);
  CHECK(one.connected);
  CHECK(b2.i[0] >= 27);
}

TEST_CASE("Cell search equals brute force on a packed polydisperse granule", "[bonds]") {
  GranuleSpec g;
  g.diameter = 300e-6;
  g.porosity = 0.45;
  g.d_min = 8e-6;
  g.components = {{0, 2600, 1, 8e-6, 16e-6, 32e-6}};
  Particles p;
  pack_granule(g, p);
  for (double max_gap : {0.05, 0.8}) {
    BondSpec s;
    s.max_gap = max_gap;
    BondList b;
    const auto rep = generate_bonds(p, s, b);
    std::set<std::pair<int, int>> want, got;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const double gap = norm(p.x[j] - p.x[i]) - p.r[i] - p.r[j];
        if (gap <= max_gap * 2 * std::min(p.r[i], p.r[j])) want.insert({int(i), int(j)});
      }
    for (std::size_t k = 0; k < b.size(); ++k) got.insert({b.i[k], b.j[k]});
    CHECK(got == want);
    CHECK(rep.length0_ratio.min > 0.98);  // overlaps below 1 % of the smaller radius
    // The 80 % threshold bonds nearly all of a packed granule into one piece. Not necessarily all:
    // at porosity 0.45, looser than random close packing, overlap removal leaves a few rattlers
    // (particles, or pairs, in a cage of neighbours farther than the threshold).
    INFO("components " << rep.components << ", isolated " << rep.isolated << " of " << p.size());
    if (max_gap == 0.8) CHECK(rep.largest_component >= 0.99 * double(p.size()));
  }
}
