// Farthest-point order over a set of mesh vertices, with the whole-surface geodesic distances
// from each chosen point: the landmarks of the symmetry maps' distortion (symmetry_maps.h) and
// of the spectral involution's motion test (spectral_symmetry.h). The first point is points[0];
// each next one is the point farthest, along the surface, from all chosen so far, so the first
// few lie at the shape's extremities.
#pragma once

#include <vector>

#include "kernels/halfedge_mesh.h"

namespace rsym {

struct FarthestPointOrder {
  std::vector<int> order;                   // L <= count indices into `points`, order[0] = 0
  std::vector<std::vector<double>> distance;  // L x P: geodesic distance from points[order[k]]
                                              // to every point (+inf in another component)
};

// points: P vertex ids of `mesh`; count >= 1. The order stops early when every point not yet
// chosen coincides with a chosen one or lies in a component no chosen point reaches (those are
// never chosen). One LocalGeodesicSolver solve per chosen point, unbounded; serial and
// deterministic (ties go to the lower index).
FarthestPointOrder farthest_point_order(const HalfedgeMesh& mesh, const std::vector<int>& points, int count);

}  // namespace rsym
