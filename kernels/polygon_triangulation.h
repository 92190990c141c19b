// Triangulation of one planar (or nearly planar) polygon by ear clipping in its best-fit plane.
//
// The plane is the one through the corners' centroid perpendicular to the Newell normal (the
// polygon's vector area), so the triangles keep the polygon's orientation whatever way it
// faces in 3D, and a non-convex polygon gets triangles inside it. A polygon without a plane
// (all corners collinear or coincident) is fanned from its first corner; a polygon in which
// ear clipping finds no ear (self-intersecting or numerically degenerate) keeps the ears
// already clipped and fans the rest.
#pragma once

#include <vector>

#include "kernels/triangle_mesh.h"

namespace rsym {

// Keeps its scratch buffers between polygons, so that triangulating every face of a polygon
// mesh does not allocate per face.
class PolygonTriangulator {
 public:
  // vertices: V x 3 positions of all vertices the polygon may use.
  // corners: corner_count vertex ids (rows of `vertices`) in the polygon's order; corner_count
  //   >= 3. Corners may repeat (a polygon touching itself).
  // triangles: corner_count - 2 triangles (3 vertex ids each, taken from `corners`) are
  //   appended, each with the polygon's orientation. A strictly convex polygon
  //   (c0 c1 ... c(n-1)) gives the fan (c0 c1 c2) (c0 c2 c3) ... (c0 c(n-2) c(n-1)).
  void triangulate(const VertexMatrix& vertices, const int* corners, int corner_count,
                   std::vector<int>& triangles);

 private:
  bool project_to_best_fit_plane(const double* xyz, const int* corners, int corner_count);
  double orientation(int a, int b, int c) const;
  bool same_position(int a, int b) const;
  bool is_ear(int before, int tip, int after) const;
  void clip_ears(const int* corners, int corner_count, std::vector<int>& triangles);

  // Corner i's coordinates in the plane's frame (u_[i], v_[i]).
  std::vector<double> u_, v_;
  // The ring of corners not clipped yet, as neighbour links.
  std::vector<int> previous_, next_;
};

}  // namespace rsym
