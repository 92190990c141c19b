// The consensus map of kernels/landmark_symmetry_map.h on an ellipsoid with axes a > b > c,
// whose isometries are known exactly: the mirrors in its coordinate planes and the half turns.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <vector>

#include "kernels/halfedge_mesh.h"
#include "kernels/landmark_symmetry_map.h"
#include "kernels/primitive_shapes.h"

namespace {

int nearest_vertex(const rsym::TriangleMesh& mesh, const Eigen::Vector3d& p) {
  int best = 0;
  for (int u = 1; u < mesh.num_vertices(); ++u)
    if ((mesh.vertices.row(u).transpose() - p).squaredNorm() < (mesh.vertices.row(best).transpose() - p).squaredNorm()) best = u;
  return best;
}

// Every vertex is a sample.
std::vector<int> every_vertex(int n) {
  std::vector<int> sample_vertex(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) sample_vertex[static_cast<std::size_t>(v)] = v;
  return sample_vertex;
}

Eigen::Vector3d mirror_x(const Eigen::Vector3d& p) { return {-p.x(), p.y(), p.z()}; }

}  // namespace

TEST_CASE("landmark_symmetry_map recovers the proposed mirror of an ellipsoid among wrong proposals", "[landmark_symmetry_map]") {
  const rsym::TriangleMesh triangles = rsym::ellipsoid(1.2, 0.9, 0.6, 1200);
  const rsym::HalfedgeMesh mesh(triangles);
  const int n = triangles.num_vertices();
  const std::vector<int> sample_vertex = every_vertex(n);
  // Proposals as partial maps give them: the x mirror on 40 vertices away from its plane, and
  // as many wrong ones of either orientation, interleaved.
  std::vector<rsym::SampleCorrespondence> proposals;
  int right = 0;
  for (int v = 0; v < n && right < 40; v += 7) {
    const Eigen::Vector3d p = triangles.vertices.row(v).transpose();
    if (std::abs(p.x()) < 0.3) continue;
    proposals.push_back({v, nearest_vertex(triangles, mirror_x(p)), -1, right});
    proposals.push_back({v, (v * 7919 + 13) % n, -1, 100 + right});
    proposals.push_back({(v * 31 + 5) % n, (v * 104729 + 7) % n, 1, 200 + right});
    ++right;
  }
  REQUIRE(right == 40);
  rsym::LandmarkSymmetryMapOptions options;
  options.radius = 0.2;
  const std::optional<rsym::LandmarkSymmetryMap> map = rsym::landmark_symmetry_map(mesh, sample_vertex, {proposals}, options);
  REQUIRE(map.has_value());
  CHECK(map->orientation == -1);
  CHECK(map->domain_size > 0.95 * n);
  int near = 0;
  for (int v = 0; v < n; ++v) {
    const int image = map->image[static_cast<std::size_t>(v)];
    if (image >= 0 && (triangles.vertices.row(image).transpose() - mirror_x(triangles.vertices.row(v).transpose())).norm() < 0.15)
      ++near;
  }
  CHECK(near >= 0.95 * n);
  // Its members are the proposals' maps that built the consensus: right ones only.
  REQUIRE(!map->members.empty());
  for (const int m : map->members) CHECK(m < 100);
}

TEST_CASE("landmark_symmetry_map gives nothing for the identity or too few proposals, and checks its input", "[landmark_symmetry_map]") {
  const rsym::TriangleMesh triangles = rsym::ellipsoid(1.2, 0.9, 0.6, 600);
  const rsym::HalfedgeMesh mesh(triangles);
  const int n = triangles.num_vertices();
  const std::vector<int> sample_vertex = every_vertex(n);
  rsym::LandmarkSymmetryMapOptions options;
  options.radius = 0.2;
  // Every vertex onto itself fits every distance but moves nothing.
  std::vector<rsym::SampleCorrespondence> identity;
  for (int v = 0; v < n; v += 10) identity.push_back({v, v, 1, v});
  CHECK_FALSE(rsym::landmark_symmetry_map(mesh, sample_vertex, {identity}, options).has_value());
  const std::vector<rsym::SampleCorrespondence> two{{0, 1, -1, 0}, {2, 3, -1, 1}};
  CHECK_FALSE(rsym::landmark_symmetry_map(mesh, sample_vertex, {two}, options).has_value());
  CHECK_FALSE(rsym::landmark_symmetry_map(mesh, sample_vertex, {}, options).has_value());
  const std::vector<rsym::SampleCorrespondence> outside{{0, n, -1, 0}};
  CHECK_THROWS_AS(rsym::landmark_symmetry_map(mesh, sample_vertex, {outside}, options), std::invalid_argument);
  rsym::LandmarkSymmetryMapOptions bad = options;
  bad.radius = 0;
  CHECK_THROWS_AS(rsym::landmark_symmetry_map(mesh, sample_vertex, {identity}, bad), std::invalid_argument);
  bad = options;
  bad.landmarks = 2;
  CHECK_THROWS_AS(rsym::landmark_symmetry_map(mesh, sample_vertex, {identity}, bad), std::invalid_argument);
}
