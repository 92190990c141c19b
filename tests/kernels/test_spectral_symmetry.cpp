// The spectral involutions of kernels/spectral_symmetry.h on a shape whose isometries are known:
// a triaxial ellipsoid (the mirrors in its coordinate planes, the half turns about its axes and
// the point reflection; all involutions), one or several of them, and their independence of the
// thread count.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <utility>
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

// The seven non-identity elements of the ellipsoid's group, as sign changes of the coordinates.
const std::array<Eigen::Vector3d, 7> kElements{{{-1, 1, 1}, {1, -1, 1}, {1, 1, -1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}}};

// The element `image` is on the most samples, and on how many: (element, count).
std::pair<std::size_t, int> best_element(const Ellipsoid& shape, const std::vector<int>& image) {
  int best_count = 0;
  std::size_t best = 0;
  for (std::size_t e = 0; e < kElements.size(); ++e) {
    int near = 0;
    for (std::size_t s = 0; s < shape.sample_vertex.size(); ++s) {
      const Eigen::Vector3d p = shape.triangles.vertices.row(shape.sample_vertex[s]).transpose();
      const Eigen::Vector3d q = shape.triangles.vertices.row(shape.sample_vertex[static_cast<std::size_t>(image[s])]).transpose();
      if ((q - p.cwiseProduct(kElements[e])).norm() < 0.15) ++near;
    }
    if (near > best_count) {
      best_count = near;
      best = e;
    }
  }
  return {best, best_count};
}

}  // namespace

TEST_CASE("spectral_symmetry_maps finds an isometry of a triaxial ellipsoid, not the identity", "[spectral_symmetry]") {
  const Ellipsoid shape(2000);
  const std::vector<int>& sample_vertex = shape.sample_vertex;
  const rsym::SpectralSymmetryOptions& options = shape.options;
  const std::vector<rsym::SpectralSymmetryMap> maps = rsym::spectral_symmetry_maps(shape.mesh, sample_vertex, options);
  REQUIRE(maps.size() == 1);
  const rsym::SpectralSymmetryMap* map = &maps[0];
  REQUIRE(map->image.size() == sample_vertex.size());
  CHECK(map->orthogonality > 0.9);
  CHECK(map->motion >= options.min_motion);
  CHECK(map->fixed_share <= options.max_fixed_share);
  CHECK(map->candidates >= 1);
  CHECK(map->refinement_distortion >= 0);
  // The map must be one element of the group on most samples, with that element's orientation.
  const auto [best, best_count] = best_element(shape, map->image);
  INFO("element " << best << " matches " << best_count << " of " << sample_vertex.size());
  CHECK(best_count > 0.9 * static_cast<double>(sample_vertex.size()));
  const int reversing = kElements[best].prod() < 0 ? -1 : 1;
  CHECK(map->orientation == reversing);
}

TEST_CASE("spectral_symmetry_maps returns distinct elements of the group, least distorted first", "[spectral_symmetry]") {
  Ellipsoid shape(2000);
  shape.options.max_maps = 7;
  const std::vector<rsym::SpectralSymmetryMap> maps = rsym::spectral_symmetry_maps(shape.mesh, shape.sample_vertex, shape.options);
  REQUIRE(maps.size() >= 3);
  CHECK(maps.size() <= 7);
  std::vector<std::size_t> found;
  for (std::size_t i = 0; i < maps.size(); ++i) {
    const auto [element, count] = best_element(shape, maps[i].image);
    INFO("map " << i << ": element " << element << " on " << count << " of " << shape.sample_vertex.size());
    CHECK(count > 0.9 * static_cast<double>(shape.sample_vertex.size()));
    CHECK(std::find(found.begin(), found.end(), element) == found.end());
    CHECK(maps[i].orientation == (kElements[element].prod() < 0 ? -1 : 1));
    if (i > 0) CHECK(maps[i].refinement_distortion >= maps[i - 1].refinement_distortion);
    found.push_back(element);
  }
  // One map when one is asked for: the first of these.
  shape.options.max_maps = 1;
  const std::vector<rsym::SpectralSymmetryMap> one = rsym::spectral_symmetry_maps(shape.mesh, shape.sample_vertex, shape.options);
  REQUIRE(one.size() == 1);
  CHECK(one[0].image == maps[0].image);
}

TEST_CASE("spectral_symmetry_maps gives the same map on 1 and on all threads and checks its options", "[spectral_symmetry]") {
  Ellipsoid shape(800);
  const rsym::HalfedgeMesh& mesh = shape.mesh;
  const std::vector<int>& sample_vertex = shape.sample_vertex;
  rsym::SpectralSymmetryOptions& options = shape.options;
  options.max_maps = 7;
  std::vector<rsym::SpectralSymmetryMap> one;
  {
    const tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
    one = rsym::spectral_symmetry_maps(mesh, sample_vertex, options);
  }
  const auto two = rsym::spectral_symmetry_maps(mesh, sample_vertex, options);
  REQUIRE(!one.empty());
  REQUIRE(one.size() == two.size());
  for (std::size_t i = 0; i < one.size(); ++i) CHECK(one[i].image == two[i].image);
  options.radius = 0;
  CHECK_THROWS_AS(rsym::spectral_symmetry_maps(mesh, sample_vertex, options), std::invalid_argument);
  options.radius = 0.1;
  options.search_eigenpairs = 41;
  CHECK_THROWS_AS(rsym::spectral_symmetry_maps(mesh, sample_vertex, options), std::invalid_argument);
}
