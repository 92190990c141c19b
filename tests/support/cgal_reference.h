// Reference geodesics computed with CGAL, for rsym's accuracy tests and benchmarks:
// - the exact polyhedral oracle (CGAL::Surface_mesh_shortest_path, Chen and Han's algorithm
//   as implemented by Xin and Wang), against which the local geodesic table of Sections 3
//   and 4 of the paper is checked (distances and log-map directions);
// - the Heat method (CGAL::Heat_method_3, Crane et al. 2013), the whole-mesh baseline the
//   geodesic-table benchmark compares rsym's speed and accuracy with.
//
// Meshes are taken as they are (call prepare_mesh() first for the paper's area-100 units):
// vertex i of the TriangleMesh is vertex i of the CGAL mesh, and every vertex must belong
// to a face. Both throw std::invalid_argument on a mesh CGAL's halfedge structure rejects
// (non-manifold or inconsistently oriented faces) or on a vertex index out of range.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "kernels/triangle_mesh.h"

namespace rsym::reference {

struct ExactGeodesics {
  // One entry per target, in the order of `targets`: the exact polyhedral geodesic distance
  // from the source (mesh units).
  std::vector<double> distance;
  // One entry per target: the unit 3D direction, at the source, of the first segment of the
  // shortest path to the target (the log-map direction); the zero vector when the target is
  // the source itself.
  std::vector<Eigen::Vector3d> first_direction;
};

// Exact shortest paths (CGAL::Surface_mesh_shortest_path) from vertex `source` to each vertex
// of `targets` on `mesh`. Cost: one whole-mesh sequence-tree build per call (about 1 s at
// 10k vertices), then one path walk per target.
ExactGeodesics exact_geodesics_from_vertex(const TriangleMesh& mesh, int source,
                                           const std::vector<int>& targets);

// Heat-method geodesic distances (CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3 with
// the default Direct mode): the Laplacian and its factorizations are built once by the
// constructor; each from_vertex() adds the source, estimates, and removes it again.
class HeatMethodDistances {
 public:
  // mesh: copied into CGAL's structure; the solver is set up here (the expensive part).
  explicit HeatMethodDistances(const TriangleMesh& mesh);
  ~HeatMethodDistances();
  HeatMethodDistances(const HeatMethodDistances&) = delete;
  HeatMethodDistances& operator=(const HeatMethodDistances&) = delete;

  // Approximate geodesic distance from vertex `source` to every vertex (V entries, mesh units).
  std::vector<double> from_vertex(int source);

 private:
  struct Solver;
  std::unique_ptr<Solver> solver_;
};

}  // namespace rsym::reference
