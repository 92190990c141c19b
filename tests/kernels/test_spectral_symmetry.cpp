// The spectral involution of kernels/spectral_symmetry.h on shapes whose isometries are known:
// a triaxial ellipsoid (the mirrors in its coordinate planes, the half turns about its axes and
// the point reflection; all involutions) and its independence of the thread count.
#include <catch2/catch.hpp>

#include <array>
#include <vector>

#include <tbb/global_control.h>

#include "kernels/halfedge_mesh.h"
#include "kernels/primitive_shapes.h"
#include "kernels/spectral_symmetry.h"

namespace {

// The triaxial ellipsoid with semi-axes 1.2, 0.9, 0.6, every other vertex a sample, r = 0.1.
struct Ellipsoid {
  rsym::TriangleMesh triangles;
  rsym::HalfedgeMesh mesh;
  std::vector<int> sample_vertex;
  rsym::SpectralSymmetryOptions options;

  explicit Ellipsoid(int target_vertices)
      : triangles(rsym::ellipsoid(1.2, 0.9, 0.6, target_vertices)), mesh(triangles) {
    for (int v = 0; v < triangles.num_vertices(); v += 2) sample_vertex.push_back(v);
    options.radius = 0.1;
  }
};

}  // namespace

TEST_CASE("spectral_symmetry_map finds an isometry of a triaxial ellipsoid, not the identity", "[spectral_symmetry]") {
  const Ellipsoid shape(2000);
  const rsym::TriangleMesh& triangles = shape.triangles;
  const std::vector<int>& sample_vertex = shape.sample_vertex;
  const rsym::SpectralSymmetryOptions& options = shape.options;
  const std::optional<rsym::SpectralSymmetryMap> map = rsym::spectral_symmetry_map(shape.mesh, sample_vertex, options);
  REQUIRE(map.has_value());
  REQUIRE(map->image.size() == sample_vertex.size());
  CHECK(map->orthogonality > 0.9);
  CHECK(map->motion >= options.min_motion);
  CHECK(map->fixed_share <= options.max_fixed_share);
  CHECK(map->candidates >= 1);
  CHECK(map->refinement_distortion >= 0);
  // The seven non-identity elements of the group, as sign changes of the coordinates; the map
  // must be one of them on most samples, with the orientation of that element.
  const std::array<Eigen::Vector3d, 7> element{{{-1, 1, 1}, {1, -1, 1}, {1, 1, -1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}}};
  int best_count = 0;
  std::size_t best = 0;
  for (std::size_t e = 0; e < element.size(); ++e) {
    int near = 0;
    for (std::size_t s = 0; s < sample_vertex.size(); ++s) {
      const Eigen::Vector3d p = triangles.vertices.row(sample_vertex[s]).transpose();
      const Eigen::Vector3d q = triangles.vertices.row(sample_vertex[static_cast<std::size_t>(map->image[s])]).transpose();
      if ((q - p.cwiseProduct(element[e])).norm() < 0.15) ++near;
    }
    if (near > best_count) {
      best_count = near;
      best = e;
    }
  }
  INFO("element " << best << " matches " << best_count << " of " << sample_vertex.size());
  CHECK(best_count > 0.9 * static_cast<double>(sample_vertex.size()));
  const int reversing = element[best].prod() < 0 ? -1 : 1;
  CHECK(map->orientation == reversing);
}

TEST_CASE("spectral_symmetry_map gives the same map on 1 and on all threads and checks its options", "[spectral_symmetry]") {
  Ellipsoid shape(800);
  const rsym::HalfedgeMesh& mesh = shape.mesh;
  const std::vector<int>& sample_vertex = shape.sample_vertex;
  rsym::SpectralSymmetryOptions& options = shape.options;
  std::optional<rsym::SpectralSymmetryMap> one;
  {
    const tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
    one = rsym::spectral_symmetry_map(mesh, sample_vertex, options);
  }
  const auto two = rsym::spectral_symmetry_map(mesh, sample_vertex, options);
  REQUIRE(one.has_value());
  REQUIRE(two.has_value());
  CHECK(one->image == two->image);
  options.radius = 0;
  CHECK_THROWS_AS(rsym::spectral_symmetry_map(mesh, sample_vertex, options), std::invalid_argument);
  options.radius = 0.1;
  options.search_eigenpairs = 41;
  CHECK_THROWS_AS(rsym::spectral_symmetry_map(mesh, sample_vertex, options), std::invalid_argument);
}
