// Poisson-disk sampling: spacing and coverage hold, results depend only on the seed.
#include <catch2/catch.hpp>

#include <algorithm>

#include "kernels/geodesic_table.h"
#include "kernels/mesh_validation.h"
#include "kernels/poisson_sampling.h"
#include "kernels/shape_generators.h"

using namespace rsym;

TEST_CASE("samples are at least s apart and cover the mesh within s", "[sampling]") {
  const HalfedgeMesh mesh(validate_and_orient(torus(1.0, 0.4, 8000)).mesh);
  const double spacing = 4 * mesh.mean_edge_length();
  const PoissonSamplingResult samples = poisson_disk_sample_vertices(mesh, {spacing, 42});
  REQUIRE(samples.sample_vertex.size() > 50);
  CHECK_FALSE(samples.every_vertex_is_sample);
  LocalGeodesicSolver solver(mesh);
  for (int s : samples.sample_vertex) {
    solver.solve(s, spacing);
    for (int v : solver.reached()) {
      if (v != s && samples.sample_of_vertex[v] >= 0) CHECK(solver.distance(v) >= spacing);
    }
  }
  // Coverage: multi-source check that every vertex lies within s of some sample.
  std::vector<char> covered(mesh.num_vertices(), 0);
  for (int s : samples.sample_vertex) {
    solver.solve(s, spacing);
    for (int v : solver.reached()) covered[v] = 1;
  }
  CHECK(std::count(covered.begin(), covered.end(), 1) == mesh.num_vertices());
}

TEST_CASE("sampling is deterministic for a seed", "[sampling][determinism]") {
  const HalfedgeMesh mesh(validate_and_orient(bumpy_sphere(1.0, 12, 0.15, 3, 4000)).mesh);
  const double spacing = 3 * mesh.mean_edge_length();
  const auto a = poisson_disk_sample_vertices(mesh, {spacing, 7});
  const auto b = poisson_disk_sample_vertices(mesh, {spacing, 7});
  const auto c = poisson_disk_sample_vertices(mesh, {spacing, 8});
  CHECK(a.sample_vertex == b.sample_vertex);
  CHECK(a.sample_vertex != c.sample_vertex);
  CHECK(seeded_permutation(10, 5) == seeded_permutation(10, 5));
}

TEST_CASE("a mesh coarser than s makes every vertex a sample, and says so", "[sampling]") {
  const HalfedgeMesh mesh(validate_and_orient(icosphere(1.0, 600)).mesh);
  const auto samples = poisson_disk_sample_vertices(mesh, {0.3 * mesh.mean_edge_length(), 1});
  CHECK(samples.every_vertex_is_sample);
  CHECK(static_cast<int>(samples.sample_vertex.size()) == mesh.num_vertices());
}

TEST_CASE("a sample cap keeps a Poisson-disk subset of the samples at a larger spacing", "[sampling]") {
  const HalfedgeMesh mesh(validate_and_orient(torus(1.0, 0.4, 8000)).mesh);
  const double spacing = 1.5 * mesh.mean_edge_length();
  PoissonSamplingOptions options{spacing, 3};
  const PoissonSamplingResult uncapped = poisson_disk_sample_vertices(mesh, options);
  options.max_samples = static_cast<int>(uncapped.sample_vertex.size() / 3);
  const PoissonSamplingResult capped = poisson_disk_sample_vertices(mesh, options);
  // The samples at s are the same; the kept ones a subset of them.
  CHECK(capped.sample_vertex == uncapped.sample_vertex);
  CHECK(capped.spacing == spacing);
  REQUIRE_FALSE(capped.kept.empty());
  CHECK(static_cast<int>(capped.kept.size()) <= options.max_samples);
  CHECK(static_cast<int>(capped.kept.size()) >= options.max_samples * 2 / 3);  // grown by the excess, not more
  CHECK(std::is_sorted(capped.kept.begin(), capped.kept.end()));
  CHECK(capped.kept_spacing > spacing);
  // kept_samples: a Poisson-disk set at kept_spacing (no two closer; every sample at s within it).
  const PoissonSamplingResult kept = kept_samples(capped);
  REQUIRE(kept.sample_vertex.size() == capped.kept.size());
  CHECK(kept.spacing == capped.kept_spacing);
  CHECK(kept.kept.empty());
  LocalGeodesicSolver solver(mesh);
  std::vector<char> near_kept(mesh.num_vertices(), 0);
  for (std::size_t k = 0; k < kept.sample_vertex.size(); ++k) {
    const int v = kept.sample_vertex[k];
    CHECK(v == capped.sample_vertex[capped.kept[k]]);
    CHECK(kept.sample_of_vertex[v] == static_cast<int>(k));
    solver.solve(v, kept.spacing);
    for (int u : solver.reached()) {
      if (solver.distance(u) > kept.spacing) continue;
      near_kept[u] = 1;
      if (u != v && kept.sample_of_vertex[u] >= 0) CHECK(solver.distance(u) >= kept.spacing);
    }
  }
  for (int v : capped.sample_vertex) CHECK(near_kept[v]);
  // A cap that does not bind keeps every sample.
  options.max_samples = static_cast<int>(uncapped.sample_vertex.size());
  CHECK(poisson_disk_sample_vertices(mesh, options).kept.empty());
  options.max_samples = -1;
  CHECK_THROWS_AS(poisson_disk_sample_vertices(mesh, options), std::invalid_argument);
}
