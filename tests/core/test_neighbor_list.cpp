// The Verlet/cell neighbour list equals a brute-force n^2 search, before and after many steps, and
// contact history survives rebuilds.
#include <catch2/catch.hpp>
#include <map>
#include <random>

#include "tests/TestSystems.hpp"

using namespace gp;
using namespace gp::test;

namespace {
std::vector<std::pair<int, int>> list_pairs(const PairList& pl) {
  std::vector<std::pair<int, int>> out;
  for (std::size_t k = 0; k < pl.size(); ++k) out.emplace_back(pl.first[k], pl.second[k]);
  return out;
}
// Pairs that must be in the list (closer than r_i + r_j + skin - 2 * displacement allowance).
bool covers(const std::vector<std::pair<int, int>>& list, const std::vector<std::pair<int, int>>& needed) {
  std::size_t a = 0;
  for (const auto& p : needed) {
    while (a < list.size() && list[a] < p) ++a;
    if (a == list.size() || list[a] != p) return false;
  }
  return true;
}
}  // namespace

TEST_CASE("Neighbour list equals brute force on random polydisperse configurations", "[neighbor]") {
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 5; ++trial) {
    Particles p;
    const int n = 500 + 300 * trial;
    for (int i = 0; i < n; ++i)
      p.add({0.02 * u(g), 0.02 * u(g), 0.01 * u(g) + (i == 0 ? 1.0 : 0.0)}, 2e-4 + 4e-4 * u(g), 2500, 0);
    NeighborSearch ns;
    ns.skin = 1e-4 * (1 + trial);
    PairList pl;
    ns.build(p, pl, 1 + trial % 3);
    CHECK(list_pairs(pl) == brute_force_pairs(p, ns.skin));
    // Blocks: every pair whose particles are in different blocks has one cross slot, and only those.
    std::vector<int> block_of(n);
    for (int b = 0; b < pl.nblocks(); ++b)
      for (int i = pl.block[b]; i < pl.block[b + 1]; ++i) block_of[i] = b;
    std::size_t cross = 0;
    for (std::size_t k = 0; k < pl.size(); ++k) {
      const bool is_cross = block_of[pl.first[k]] != block_of[pl.second[k]];
      CHECK((pl.cross_slot[k] >= 0) == is_cross);
      if (is_cross) {
        CHECK(pl.cross_pair[pl.cross_slot[k]] == int(k));
        const int b = block_of[pl.second[k]];
        CHECK(pl.cross_slot[k] >= pl.cross_offset[b]);
        CHECK(pl.cross_slot[k] < pl.cross_offset[b + 1]);
        ++cross;
      }
    }
    CHECK(cross == pl.cross_pair.size());
  }
}

TEST_CASE("Neighbour list stays complete over many steps of a dynamic bed, history survives rebuilds", "[neighbor]") {
  Interaction ia;
  ia.restitution = 0.5;
  ia.sliding_friction = 0.5;
  Material m{"soft", 2500, 1e7, 0.3};
  System s = one_material_system(m, ia);
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 400; ++i) s.p.add({0.004 * u(g), 0.004 * u(g), 0.004 * u(g)}, 3e-4 + 1e-4 * u(g), 2500, 0, {0.5 * u(g), 0.5 * u(g), 0.5 * u(g)});
  s.gravity = {};
  s.sort_particles = true;  // storage is re-sorted at every rebuild: histories must follow
  // Spheres randomly placed overlap: that is fine here, they fly apart and collide.
  auto k = kernel(s);
  s.dt = 2e-6;
  start(s, *k, 1e-4);
  long rebuilds0 = s.search.rebuilds;
  int nonzero = 0, kept = 0;
  for (int n = 0; n < 3000; ++n) {
    step(s, *k);
    if (n % 100 == 0) {
      // All pairs actually in contact must be in the list (the skin covers movement since the rebuild).
      auto contact = brute_force_pairs(s.p, 0.0);
      REQUIRE(covers(list_pairs(s.pairs), contact));
      // A pair in contact over a rebuild keeps its tangential history (merge on sorted pairs), also
      // when the storage is re-sorted (pairs are compared by particle id, history oriented by id).
      auto oriented = [&](const PairList& pl, const std::vector<int>& id) {
        std::map<std::pair<int, int>, Vec3> out;
        for (std::size_t q = 0; q < pl.size(); ++q) {
          const int a = id[pl.first[q]], b = id[pl.second[q]];
          if (norm2(pl.state[q].xi) == 0) continue;
          out[{std::min(a, b), std::max(a, b)}] = a < b ? pl.state[q].xi : -pl.state[q].xi;
        }
        return out;
      };
      const auto before = oriented(s.pairs, s.p.id);
      s.p.x[0] += Vec3{1e-12, 0, 0};  // any change: the sort may renumber
      rebuild_neighbors(s);
      const auto after = oriented(s.pairs, s.p.id);
      for (const auto& [key, xi] : before) {
        ++nonzero;
        auto it = after.find(key);
        if (it != after.end() && norm2(it->second - xi) == 0) ++kept;
      }
    }
  }
  CHECK(s.search.rebuilds > rebuilds0 + 5);
  CHECK(nonzero > 10);
  CHECK(kept == nonzero);
}
