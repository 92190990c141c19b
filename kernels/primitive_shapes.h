// Analytic shapes with known symmetries, generated in code, for testing symmetry detection.
//
// Every generator returns a closed or bounded manifold triangle mesh with consistent
// counter-clockwise orientation seen from outside (outward normals; +z for the flat and wavy
// patches), near-equilateral triangles and near-uniform edge lengths, because the meshes feed
// accurate geodesic computations. `target_vertices` is approximate (typically within 10 %).
// Everything is deterministic: randomness comes from a seeded std::mt19937_64 mapped to
// [0,1) by hand, so results are identical across standard libraries.
#pragma once

#include <cstdint>

#include "kernels/triangle_mesh.h"

namespace rsym {

// Constant curvature: every disk maps onto every other (3-slippable everywhere).
// Geodesic (class I) subdivision of the icosahedron, projected to the sphere and relaxed.
TriangleMesh icosphere(double radius = 1.0, int target_vertices = 5000);

// Flat with boundary: interior disks are 3-slippable (translations and rotations).
// Triangular grid in z = 0 covering [0,width] x [0,height] exactly.
TriangleMesh plane_patch(double width = 2.0, double height = 1.0, int target_vertices = 5000);

// Intrinsically flat but extrinsically curved: tests that the analysis is intrinsic.
// Open tube around the z axis, z in [0,height], triangular grid wrapped around.
TriangleMesh cylinder(double radius = 0.5, double height = 2.0, int target_vertices = 5000);

// 1-slippable: only the rotation about the axis (plus discrete mirrors) is an isometry.
// Torus around the z axis. Choice: the v (tube) rows are placed uniformly in the conformal
// coordinate w(v) = integral a / (R + a cos v) dv and every ring has the same number of
// vertices, so the triangles are near-equilateral in 3-D everywhere (their size follows
// R + a cos v, edge ratio about (R+a)/(R-a)).
TriangleMesh torus(double major_radius = 1.0, double minor_radius = 0.35,
                   int target_vertices = 6000);

// a == b: ellipsoid of revolution (1-slippable); distinct axes: triaxial (0-slippable).
// Icosphere mapped onto the ellipsoid, then area-weighted tangential relaxation with Newton
// reprojection onto the implicit surface.
TriangleMesh ellipsoid(double a = 1.2, double b = 0.9, double c = 0.6, int target_vertices = 5000);

// Flat faces are 3-slippable, edges and corners break it. Centred at the origin; six
// subdivided squares sharing boundary vertices, alternating diagonals (right isosceles).
TriangleMesh cube(double edge = 1.0, int target_vertices = 5000);

// Developable: intrinsically flat, extrinsically curved (the analysis must be intrinsic).
// z = amplitude sin(2 pi x / wavelength) over x in [0,width], y in [0,height]; the grid is
// uniform in ARCLENGTH along x, so triangles are uniform intrinsically.
TriangleMesh wavy_sheet(double width = 2.0, double height = 1.0, double amplitude = 0.1,
                        double wavelength = 1.0, int target_vertices = 5000);

// Same vertices/faces as wavy_sheet(...) with the same arguments, unrolled flat into z = 0:
// vertex i sits at (arclength s_i, y_i, 0) with x in [0, wavy_sheet_arclength(...)].
TriangleMesh wavy_sheet_flat_domain(double width = 2.0, double height = 1.0,
                                    double amplitude = 0.1, double wavelength = 1.0,
                                    int target_vertices = 5000);

// Arclength of the curve z = amplitude sin(2 pi x / wavelength), x in [0,width].
double wavy_sheet_arclength(double width = 2.0, double amplitude = 0.1, double wavelength = 1.0);

// No continuous symmetry (0-slippable) but locally sphere-like: random smooth bumps.
// Icosphere with `bump_count` Gaussian bumps (angular sigma `bump_width` rad, heights in
// [0.5,1] x bump_height) displaced along the radial normal; centres from `seed`.
TriangleMesh bumpy_sphere(double radius = 1.0, int bump_count = 12, double bump_height = 0.15,
                          std::uint64_t seed = 1, int target_vertices = 6000,
                          double bump_width = 0.35);

// A polyhedron whose isometry group is the dihedral group D5 and nothing more. Its corners are
// the vertices of an icosphere of frequency `coarse_frequency` (one vertex on +z, a mirror
// plane of the icosahedron on y = 0); each D5 orbit of them gets its own random radius in
// [1 - radius_spread, 1 + radius_spread] and, where no mirror or the axis holds it, its own
// small turn off the sphere (both from `seed`); flat triangles join them, split into about
// `target_vertices` vertices (a finer icosphere carried onto the faces). Intrinsically it is
// flat except at the corners, cone points whose angle deficits and mutual distances differ
// from orbit to orbit, so a disk holding three or more of them maps only onto its images under
// D5: rotations by 2 pi j / 5 about z and the mirrors through the vertical planes at azimuths
// pi j / 5. (A disk holding just two has a local reflection, about the geodesic joining them:
// a partial symmetry outside D5; the frequency sets how many a disk holds.)
TriangleMesh dihedral_polyhedron(int coarse_frequency = 7, double radius_spread = 0.2,
                                 std::uint64_t seed = 1, int target_vertices = 12000);

}  // namespace rsym
