#include "kernels/poisson_sampling.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "kernels/local_geodesics.h"

namespace rsym {
namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::vector<int> seeded_permutation(int n, std::uint64_t seed) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::uint64_t state = seed;
  for (int i = n - 1; i > 0; --i) {
    // Multiply-shift maps 64 random bits to [0, i] without modulo bias worth mentioning.
    const auto j = static_cast<int>(
        (static_cast<unsigned __int128>(splitmix64(state)) * static_cast<unsigned>(i + 1)) >> 64);
    std::swap(order[i], order[j]);
  }
  return order;
}

namespace {

// One dart-throwing pass over `order` (mesh vertices, each visited once): the vertices chosen,
// in the order chosen.
std::vector<int> dart_throwing(const HalfedgeMesh& mesh, const std::vector<int>& order, double spacing,
                               LocalGeodesicSolver& solver) {
  std::vector<char> covered(static_cast<std::size_t>(mesh.num_vertices()), 0);
  std::vector<int> chosen;
  for (int v : order) {
    if (covered[static_cast<std::size_t>(v)]) continue;
    chosen.push_back(v);
    solver.solve(v, spacing);
    for (int u : solver.reached()) {
      if (solver.distance(u) < spacing) covered[static_cast<std::size_t>(u)] = 1;
    }
  }
  return chosen;
}

}  // namespace

PoissonSamplingResult poisson_disk_sample_vertices(const HalfedgeMesh& mesh,
                                                   const PoissonSamplingOptions& options) {
  if (!(options.spacing > 0)) throw std::invalid_argument("poisson_disk_sample_vertices: spacing must be positive");
  if (options.max_samples < 0) throw std::invalid_argument("poisson_disk_sample_vertices: max_samples must be >= 0");
  const int num_v = mesh.num_vertices();
  LocalGeodesicSolver solver(mesh);
  PoissonSamplingResult result;
  result.spacing = options.spacing;
  result.sample_vertex = dart_throwing(mesh, seeded_permutation(num_v, options.seed), options.spacing, solver);
  result.sample_of_vertex.assign(static_cast<std::size_t>(num_v), -1);
  for (std::size_t k = 0; k < result.sample_vertex.size(); ++k)
    result.sample_of_vertex[static_cast<std::size_t>(result.sample_vertex[k])] = static_cast<int>(k);
  result.every_vertex_is_sample = static_cast<int>(result.sample_vertex.size()) == num_v;

  const auto cap = static_cast<std::size_t>(options.max_samples);
  if (cap == 0 || result.sample_vertex.size() <= cap) return result;
  // The kept subset: dart throwing over the samples only, in a seeded order of their own.
  std::vector<int> order;
  for (int k : seeded_permutation(static_cast<int>(result.sample_vertex.size()), options.seed))
    order.push_back(result.sample_vertex[static_cast<std::size_t>(k)]);
  double spacing = options.spacing;
  std::size_t count = result.sample_vertex.size();
  std::vector<int> chosen;
  while (count > cap) {
    spacing *= 1.02 * std::sqrt(static_cast<double>(count) / static_cast<double>(cap));
    chosen = dart_throwing(mesh, order, spacing, solver);
    count = chosen.size();
  }
  for (int v : chosen) result.kept.push_back(result.sample_of_vertex[static_cast<std::size_t>(v)]);
  std::sort(result.kept.begin(), result.kept.end());
  result.kept_spacing = spacing;
  return result;
}

PoissonSamplingResult kept_samples(const PoissonSamplingResult& sampled) {
  if (sampled.kept.empty()) return sampled;
  PoissonSamplingResult kept;
  kept.spacing = sampled.kept_spacing;
  kept.sample_of_vertex.assign(sampled.sample_of_vertex.size(), -1);
  for (int k : sampled.kept) {
    kept.sample_of_vertex[static_cast<std::size_t>(sampled.sample_vertex[static_cast<std::size_t>(k)])] =
        static_cast<int>(kept.sample_vertex.size());
    kept.sample_vertex.push_back(sampled.sample_vertex[static_cast<std::size_t>(k)]);
  }
  return kept;
}

}  // namespace rsym
