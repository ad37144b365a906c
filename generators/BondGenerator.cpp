#include "generators/BondGenerator.hpp"
#include "generators/PolydisperseSearch.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace gp {

namespace {

// Union-find with path halving and union by size (connectivity of the bond network).
struct DisjointSets {
  std::vector<int> parent;
  std::vector<long> size;
  explicit DisjointSets(int n) : parent(n), size(n, 1) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size[a] < size[b]) std::swap(a, b);
    parent[b] = a;
    size[a] += size[b];
  }
};

Quantiles quantiles(std::vector<double> v) {
  Quantiles q;
  if (v.empty()) return q;
  std::sort(v.begin(), v.end());
  auto at = [&](double f) { return v[std::size_t(f * double(v.size() - 1) + 0.5)]; };  // nearest rank
  q.min = v.front();
  q.q10 = at(0.1);
  q.q50 = at(0.5);
  q.q90 = at(0.9);
  q.max = v.back();
  q.mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
  return q;
}

}  // namespace

BondReport generate_bonds(const Particles& p, const BondSpec& spec, BondList& bonds, int ratio_bins) {
  if (!(spec.max_gap >= spec.min_gap)) throw std::invalid_argument("bond generator: max_gap must not be below min_gap");
  if (!(spec.diameter_fraction > 0)) throw std::invalid_argument("bond generator: diameter fraction must be positive");
  if (ratio_bins < 1) throw std::invalid_argument("bond generator: need at least one histogram bin");
  const std::size_t last = std::min(spec.last, p.size());
  const std::size_t first = std::min(spec.first, last);
  const int n = int(last - first);
  const bool absolute = spec.gap_unit == BondSpec::GapUnit::Absolute;
  BondReport rep;
  rep.particles = n;
  if (n == 0) return rep;

  // Each pair is tested once, within the largest centre distance a bond can have from its larger
  // particle: 2 r_i + max gap (a fraction applies to the smaller diameter, at most 2 r_i).
  const Vec3* x = p.x.data() + first;
  const double* r = p.r.data() + first;
  const double g_pos = std::max(spec.max_gap, 0.0);
  std::vector<std::pair<int, int>> found;
  for_each_nearby_pair(x, r, n, [&](double ri) { return 2 * ri + (absolute ? g_pos : g_pos * 2 * ri); },
                       [&](int i, int j) {
                         const double scale = absolute ? 1.0 : 2 * std::min(r[i], r[j]);
                         const double gap = norm(x[j] - x[i]) - (r[i] + r[j]);
                         if (gap >= spec.min_gap * scale && gap <= spec.max_gap * scale)
                           found.emplace_back(std::min(i, j), std::max(i, j));
                       });
  std::sort(found.begin(), found.end());  // bond order independent of the grid

  DisjointSets sets(n);
  std::vector<int> per_particle(n, 0);
  std::vector<double> lengths, ratios;
  lengths.reserve(found.size());
  ratios.reserve(found.size());
  for (const auto& [i, j] : found) {
    const double l0 = norm(x[j] - x[i]);
    lengths.push_back(l0);
    ratios.push_back(l0 / (r[i] + r[j]));
    ++per_particle[i];
    ++per_particle[j];
    sets.unite(i, j);
  }
  rep.bonds = long(found.size());
  rep.bonds_per_particle_mean = 2.0 * double(rep.bonds) / n;
  rep.bonds_per_particle_min = *std::min_element(per_particle.begin(), per_particle.end());
  rep.bonds_per_particle_max = *std::max_element(per_particle.begin(), per_particle.end());
  rep.isolated = long(std::count(per_particle.begin(), per_particle.end(), 0));
  rep.length0 = quantiles(lengths);
  rep.length0_ratio = quantiles(ratios);
  rep.ratio_lo = rep.length0_ratio.min;
  rep.ratio_hi = rep.length0_ratio.max;
  rep.ratio_histogram.assign(std::size_t(ratio_bins), 0);
  for (double q : ratios) {
    const double span = rep.ratio_hi - rep.ratio_lo;
    const int b = span > 0 ? std::min(int((q - rep.ratio_lo) / span * ratio_bins), ratio_bins - 1) : 0;
    ++rep.ratio_histogram[std::size_t(b)];
  }
  for (int i = 0; i < n; ++i)
    if (sets.find(i) == i) rep.component_sizes.push_back(sets.size[i]);
  std::sort(rep.component_sizes.begin(), rep.component_sizes.end(), std::greater<>());
  rep.components = long(rep.component_sizes.size());
  rep.largest_component = rep.component_sizes.front();
  rep.connected = rep.components == 1;

  if (spec.require_connected && !rep.connected) {
    const std::string unit = absolute ? " m" : " x the smaller diameter";
    throw std::runtime_error("bond network is not connected: " + std::to_string(rep.components) +
                             " components, the largest holds " + std::to_string(rep.largest_component) + " of " +
                             std::to_string(n) + " particles (" + std::to_string(rep.isolated) +
                             " without any bond); raise max_gap (now " + std::to_string(spec.max_gap) + unit + ")");
  }
  // Added only now, so a refused network leaves `bonds` as it was.
  bonds.i.reserve(bonds.size() + found.size());
  for (std::size_t k = 0; k < found.size(); ++k) {
    const auto [i, j] = found[k];
    bonds.add(int(first) + i, int(first) + j, spec.diameter_fraction * 2 * std::min(r[i], r[j]), lengths[k],
              spec.material);
  }
  return rep;
}

}  // namespace gp
