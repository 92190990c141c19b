// Poisson-disk sampling: spacing and coverage hold, results depend only on the seed.
#include <catch2/catch.hpp>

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
