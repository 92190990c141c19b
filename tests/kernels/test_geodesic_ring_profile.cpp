// Geodesic ring profiles (kernels/geodesic_ring_profile.h): the ring convention, the
// scale-free distance, ring counts that follow the ring areas on a flat patch, and invariance
// under an isometric bending (the wavy sheet and its flat domain share vertices and faces).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "kernels/errors.h"
#include "kernels/geodesic_ring_profile.h"
#include "kernels/halfedge_mesh.h"
#include "kernels/geodesic_table.h"
#include "kernels/shape_generators.h"

using namespace rsym;

namespace {

GeodesicTable every_vertex_rows(const TriangleMesh& mesh, double max_distance) {
  const HalfedgeMesh halfedge(mesh);
  std::vector<int> samples(halfedge.num_vertices());
  std::iota(samples.begin(), samples.end(), 0);
  return compute_geodesic_table(halfedge, samples, {max_distance});
}

// The vertex nearest (x, y) in the mesh's parameter plane (x, y of the vertices).
int vertex_near(const TriangleMesh& mesh, double x, double y) {
  int best = 0;
  double best_d = 1e300;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double d = std::hypot(mesh.vertices(v, 0) - x, mesh.vertices(v, 1) - y);
    if (d < best_d) best_d = d, best = v;
  }
  return best;
}

}  // namespace

TEST_CASE("ring profile: ring j holds (j R/n, (j+1) R/n], the ends fall into the end rings", "[ring-profile]") {
  GeodesicRow one_row;
  one_row.distance = {0.0f, 0.1f, 0.25f, 0.2500001f, 0.5f, 0.99f, 1.0f, 1.0000001f};
  one_row.angle.resize(one_row.distance.size());
  for (std::size_t j = 0; j < one_row.distance.size(); ++j) one_row.neighbor.push_back(static_cast<int>(j) + 1);
  const GeodesicTable table = GeodesicTable::from_rows({one_row, GeodesicRow{}}, 1.0);
  const GeodesicTable::Row& row = table.row(0);
  const std::vector<double> profile = geodesic_ring_profile(row, 1.0, 4);
  // 0 and 0.1 and 0.25 -> ring 0; 0.2500001 and 0.5 -> ring 1; 0.99, 1.0 and 1.0000001 -> ring 3.
  CHECK(profile == std::vector<double>{3, 2, 0, 3});
  CHECK(geodesic_ring_profile(table.row(1), 1.0, 3) == std::vector<double>{0, 0, 0});
  CHECK_THROWS_AS(geodesic_ring_profile(row, 0.0, 4), InvalidInputException);
  CHECK_THROWS_AS(geodesic_ring_profile(row, 1.0, 0), InvalidInputException);
}

TEST_CASE("ring profile distance: 0 for equal profiles, 1 against an empty one, scale-free", "[ring-profile]") {
  const std::vector<double> a{1, 2, 3}, b{0, 0, 5}, c{4, 0, 0}, empty(3, 0.0);
  CHECK(ring_profile_distance(a, a) == 0.0);
  CHECK(ring_profile_distance(empty, empty) == 0.0);
  CHECK(ring_profile_distance(a, empty) == Approx(1.0));
  // No ring in common: sqrt(5^2 + 4^2) / (5 + 4).
  CHECK(ring_profile_distance(b, c) == Approx(std::sqrt(41.0) / 9.0));
  CHECK(ring_profile_distance(a, b) == Approx(ring_profile_distance(b, a)));
  // Scaling both profiles (a denser sampling of the same surface) leaves the distance.
  const std::vector<double> a3{3, 6, 9}, b3{0, 0, 15};
  CHECK(ring_profile_distance(a3, b3) == Approx(ring_profile_distance(a, b)));
  CHECK_THROWS_AS(ring_profile_distance(a, {1, 2}), InvalidInputException);
}

TEST_CASE("ring profile on a flat patch: the counts follow the ring areas", "[ring-profile]") {
  // Interior vertex of a uniform grid, far from the boundary: ring j of width w has area
  // pi w^2 (2 j + 1), so its count over ring 0's is 2 j + 1 up to the grid's discreteness.
  const TriangleMesh patch = plane_patch(2.0, 2.0, 8000);
  const double max_distance = 0.6;
  const auto rows = every_vertex_rows(patch, max_distance);
  const int centre = vertex_near(patch, 1.0, 1.0);
  const std::vector<double> profile = geodesic_ring_profile(rows[centre], max_distance, 6);
  const double total = std::accumulate(profile.begin(), profile.end(), 0.0);
  // Vertex density: the patch's vertices over its area.
  const double expected_total = M_PI * max_distance * max_distance * patch.num_vertices() / 4.0;
  CHECK(total == Approx(expected_total).epsilon(0.05));
  for (int j = 2; j < 6; ++j) {
    INFO("ring " << j << ": " << profile[j]);
    CHECK(profile[j] / total == Approx((2.0 * j + 1) / 36.0).epsilon(0.1));
  }
}

TEST_CASE("ring profile is intrinsic: a bent sheet keeps its profiles, its boundary does not", "[ring-profile]") {
  // wavy_sheet and wavy_sheet_flat_domain have the same vertices and faces, and the sheet is
  // an isometric bending of the flat domain: every vertex keeps its geodesic distances.
  const double width = 2.0, height = 1.0, amplitude = 0.12, wavelength = 0.8;
  const TriangleMesh bent = wavy_sheet(width, height, amplitude, wavelength, 6000);
  const TriangleMesh flat = wavy_sheet_flat_domain(width, height, amplitude, wavelength, 6000);
  REQUIRE(bent.num_vertices() == flat.num_vertices());
  const double max_distance = 0.3;
  const auto bent_rows = every_vertex_rows(bent, max_distance);
  const auto flat_rows = every_vertex_rows(flat, max_distance);
  const double length = wavy_sheet_arclength(width, amplitude, wavelength);
  const int interior = vertex_near(flat, 0.5 * length, 0.5 * height);
  const int corner = vertex_near(flat, 0.0, 0.0);
  double largest_same_vertex = 0;
  for (int v = 0; v < flat.num_vertices(); v += 7)
    largest_same_vertex = std::max(largest_same_vertex,
                                   ring_profile_distance(geodesic_ring_profile(bent_rows[v], max_distance, 8),
                                                         geodesic_ring_profile(flat_rows[v], max_distance, 8)));
  const double interior_to_corner = ring_profile_distance(geodesic_ring_profile(flat_rows[interior], max_distance, 8),
                                                          geodesic_ring_profile(bent_rows[corner], max_distance, 8));
  INFO("largest bent-flat distance of one vertex " << largest_same_vertex << ", interior to corner "
                                                   << interior_to_corner);
  std::printf("ring profiles: bent against flat, largest over every 7th vertex %.4f; interior against corner %.3f\n",
              largest_same_vertex, interior_to_corner);
  CHECK(largest_same_vertex < 0.05);
  CHECK(interior_to_corner > 0.4);
}
