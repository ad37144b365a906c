// Granule beds: copies of templates placed in a die never overlap each other, the die or the floor;
// each copy is a rigid rotation of its template (bond lengths kept); random orientations are
// uniform; the same seed gives the same bed.
#include <catch2/catch.hpp>

#include <cmath>

#include "generators/BondGenerator.hpp"
#include "generators/GranulePacking.hpp"
#include "generators/GranulePlacement.hpp"

using namespace gp;

namespace {

GranuleTemplate make_template(double diameter, std::uint64_t seed) {
  GranuleSpec g;
  g.diameter = diameter;
  g.porosity = 0.45;
  g.d_min = diameter / 12;
  g.seed = seed;
  g.components = {{0, 2600, 1, diameter / 11, diameter / 9, diameter / 7}};
  Particles p;
  pack_granule(g, p);
  GranuleTemplate t;
  BondSpec bs;
  bs.max_gap = 0.3;
  generate_bonds(p, bs, t.bonds);
  t.x = p.x;
  t.r = p.r;
  t.material = p.material;
  return t;
}

PlacementSpec die_spec(std::vector<int> counts, std::uint64_t seed) {
  PlacementSpec s;
  s.die_radius = 1.0e-3;
  s.axis_x = 0.2e-3;
  s.axis_y = -0.1e-3;
  s.floor_z = 0.5e-3;
  s.counts = counts;
  s.seed = seed;
  return s;
}

}  // namespace

TEST_CASE("Placed granules overlap neither each other nor the die nor the floor", "[granule][placement]") {
  const GranuleTemplate a = make_template(400e-6, 1), b = make_template(250e-6, 2);
  const PlacementSpec spec = die_spec({12, 20}, 5);
  Particles p;
  BondList bonds;
  const PlacementReport rep = place_granules({&a, &b}, spec, {2600}, 0, p, bonds);
  REQUIRE(rep.granules.size() == 32);
  REQUIRE(p.size() == 12 * a.r.size() + 20 * b.r.size());
  REQUIRE(bonds.size() == 12 * a.bonds.size() + 20 * b.bonds.size());
  int na = 0;
  for (const auto& g : rep.granules) na += g.type == 0;
  CHECK(na == 12);

  std::vector<int> owner(p.size());
  for (std::size_t g = 0; g < rep.granules.size(); ++g)
    for (std::size_t k = 0; k < rep.granules[g].count; ++k) owner[rep.granules[g].first + k] = int(g);
  // No particle of one granule overlaps a particle of another.
  double worst = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (owner[i] != owner[j]) worst = std::min(worst, norm(p.x[j] - p.x[i]) - p.r[i] - p.r[j]);
  CHECK(worst > 0);
  // Inside the die and above the floor.
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(std::hypot(p.x[i].x - spec.axis_x, p.x[i].y - spec.axis_y) + p.r[i] <= spec.die_radius);
    CHECK(p.x[i].z - p.r[i] >= spec.floor_z);
  }
  // Bonds stay inside their granule, and copies are rigid: every bond keeps its length L0.
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    CHECK(owner[bonds.i[k]] == owner[bonds.j[k]]);
    CHECK(std::abs(norm(p.x[bonds.j[k]] - p.x[bonds.i[k]]) - bonds.length0[k]) < 1e-12 * bonds.length0[k]);
  }
  // The bed rests on the floor: some granule touches it (bounding sphere plus the clearance).
  double lowest = 1e300;
  for (const auto& g : rep.granules) lowest = std::min(lowest, g.center.z - g.bounding_radius);
  CHECK(lowest == Approx(spec.floor_z).margin(1e-12));
  CHECK(rep.bed_top > spec.floor_z);
  CHECK(rep.bounding_packing > 0.2);
  CHECK(rep.bounding_packing < 0.74);
}

TEST_CASE("Random orientations are uniform and the same seed gives the same bed", "[granule][placement]") {
  const GranuleTemplate a = make_template(200e-6, 3);
  PlacementSpec spec = die_spec({400}, 11);
  spec.die_radius = 3e-3;
  Particles p, q;
  BondList b1, b2;
  const PlacementReport r1 = place_granules({&a}, spec, {2600}, 0, p, b1);
  place_granules({&a}, spec, {2600}, 0, q, b2);
  REQUIRE(p.size() == q.size());
  for (std::size_t i = 0; i < p.size(); ++i) REQUIRE(norm2(p.x[i] - q.x[i]) == 0.0);
  // A body axis of the template (from the centre to its first particle) after rotation: for
  // uniform rotations its mean over 400 copies is 0 within about 3/sqrt(3 x 400) = 0.09 per
  // component, and the mean of z^2 is 1/3.
  Vec3 mean{};
  double z2 = 0;
  for (const auto& g : r1.granules) {
    const Vec3 u = (p.x[g.first] - g.center) / norm(a.x[0]);
    mean += u;
    z2 += u.z * u.z;
  }
  mean = mean / double(r1.granules.size());
  z2 /= double(r1.granules.size());
  CHECK(std::abs(mean.x) < 0.09);
  CHECK(std::abs(mean.y) < 0.09);
  CHECK(std::abs(mean.z) < 0.09);
  CHECK(z2 == Approx(1.0 / 3).margin(0.05));
  // Another seed: another bed.
  spec.seed = 12;
  Particles s;
  BondList b3;
  place_granules({&a}, spec, {2600}, 0, s, b3);
  double moved = 0;
  for (std::size_t i = 0; i < p.size(); ++i) moved = std::max(moved, norm(p.x[i] - s.x[i]));
  CHECK(moved > 1e-5);
  // As generated: no rotation.
  spec.random_orientation = false;
  Particles t;
  BondList b4;
  const PlacementReport r4 = place_granules({&a}, spec, {2600}, 0, t, b4);
  for (std::size_t k = 0; k < a.r.size(); ++k) CHECK(norm(t.x[r4.granules[7].first + k] - r4.granules[7].center - a.x[k]) < 1e-15);
}

TEST_CASE("A granule wider than the die is refused", "[granule][placement]") {
  const GranuleTemplate a = make_template(400e-6, 1);
  PlacementSpec spec = die_spec({1}, 1);
  spec.die_radius = 150e-6;
  Particles p;
  BondList b;
  CHECK_THROWS_WITH(place_granules({&a}, spec, {2600}, 0, p, b), Catch::Contains("does not fit in the die"));
}
