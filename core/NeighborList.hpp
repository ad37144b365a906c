// NeighborList: cell list + Verlet list with a skin, as a half list in CSR form (pairs i<j sorted by
// (i, j)). Contact history lives in an array parallel to the pairs and is carried over rebuilds by a
// merge of the old and new sorted pair lists (no maps). A transpose (pairs where p is the second
// particle) lets forces be gathered per particle without write races, so the result does not depend
// on the thread count.
#pragma once
#include <vector>

#include "core/Particles.hpp"
#include "models/ContactState.hpp"

namespace gp {

struct PairList {
  std::vector<int> offset;  // size n+1: pairs with first particle i are [offset[i], offset[i+1])
  std::vector<int> first;   // first particle of each pair (i)
  std::vector<int> second;  // second particle of each pair (j > i)
  std::vector<ContactState> state;  // history per pair (zero when not in contact)
  std::vector<int> t_offset;  // size n+1: pairs whose second particle is p are t_pair[t_offset[p] .. t_offset[p+1])
  std::vector<int> t_pair;
  std::size_t size() const { return second.size(); }
};

struct NeighborSearch {
  double skin = 0;
  std::vector<Vec3> x_at_build;  // positions at the last rebuild
  long rebuilds = 0;

  // Rebuilds the pair list for all pairs closer than ri + rj + skin, keeping the history of pairs that
  // survive. Uses a cell list of cell size 2 r_max + skin.
  void build(const Particles& p, PairList& pairs);
};

// Reference O(n^2) search (tests only): all pairs i<j with distance < ri + rj + skin, sorted.
std::vector<std::pair<int, int>> brute_force_pairs(const Particles& p, double skin);

}  // namespace gp
