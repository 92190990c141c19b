// Marching tetrahedra: a closed triangle mesh of the zero set of an implicit surface,
// extracted on a regular grid whose cubes are split into 6 tetrahedra (Kuhn subdivision,
// all sharing the cube's main diagonal, so neighbouring cubes' faces match).
#pragma once

#include "kernels/implicit_surface.h"
#include "kernels/triangle_soup.h"

namespace rsym {

// surface: the field, sampled at origin + spacing (i, j, k) for i = 0..nx-1 with
//   nx = ceil((upper.x - origin.x) / spacing) + 1 (likewise y, z), so the grid covers
//   [origin, upper]. Samples on the grid's outer layer are raised to at least 1, so the
//   output is closed even where the surface leaves the grid.
// spacing: the cube edge h > 0.
// Returns one point per grid edge whose end values change sign (the zero of the linear
// interpolant, kept within 5 %..95 % of the edge so no two points coincide) and the
// triangles of every tetrahedron the surface crosses (one, or two for a quad), oriented
// counter-clockwise seen from outside (from the negative toward the positive values).
// Points and triangles appear in the order cubes are visited (x fastest, then y, then z).
TriangleSoup marching_tetrahedra(const ImplicitSurface& surface, const Eigen::Vector3d& origin,
                                 const Eigen::Vector3d& upper, double spacing);

}  // namespace rsym
