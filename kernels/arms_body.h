// A body with arms, meshed from an implicit surface: the shapes whose partial symmetries
// are discrete (congruent arm tips) rather than continuous. The mesh has the properties of
// the other generators (kernels/primitive_shapes.h): closed, manifold, outward oriented,
// near-equilateral triangles, `target_vertices` approximate, deterministic for a seed.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "kernels/triangle_mesh.h"

namespace rsym {

// k intrinsically identical arms whose tips are 0-slippable (egg-shaped cross-section, only
// a mirror symmetry), so partial symmetries pair the tips discretely.
struct ArmsBody {
  TriangleMesh mesh;
  std::vector<int> tip_vertices;            // vertex index of each arm tip (arm order)
  std::vector<Eigen::Vector3d> tip_points;  // exact tip point on the surface (arm axis end)
  double arm_tip_rigid_length = 0.0;        // length from the tip along the arm that is
                                            // rigidly identical for all arms (bent or not;
                                            // 0 when the arms differ)
};

// Body: flattened ellipsoid (radii 1, 1, 0.6). Arm i points along angle 2 pi i / k in the
// equatorial plane; axis from the centre to s = 3.2 plus an ellipsoidal cap of length 0.3
// (tip at distance 3.5), egg-shaped cross-section (0.28 wide, 0.22 high, wider on top),
// joined to the body with a smooth union. bend_angles[i] (radians, missing = 0) bends arm i
// up (+) or down (-) about its sideways axis over a circular arc of radius 0.7 centred at
// s = 2.2; the distal part is a rigid copy of the straight arm (tips identical, metric of
// the arc only nearly preserved). Meshed by marching tetrahedra on the implicit surface,
// then isotropic remeshing (split/collapse/flip, area-weighted tangential smoothing, Newton
// projection). `seed` only jitters the marching grid (the geometry does not depend on it).
ArmsBody arms_body(int arm_count = 5, std::uint64_t seed = 1, int target_vertices = 6000,
                   const std::vector<double>& bend_angles = {});

// One arm of the general arms body; the defaults are the identical arms above.
struct ArmShape {
  double azimuth = 0.0;       // direction of the axis in the equatorial plane (radians)
  double elevation = 0.0;     // the axis's angle above that plane (radians, |elevation| <= pi/4)
  double half_width = 0.28;   // cross-section half-width at mid-height (1.35x on top, 0.65x below)
  double half_height = 0.22;  // cross-section half-height
  double length = 3.2;        // axis length from the body centre to the start of the tip cap
  double cap = 0.3;           // length of the ellipsoidal tip cap
  double bend = 0.0;          // bend about the sideways axis (radians, |bend| <= pi/2, as above)
  // Beads: from the body's equatorial radius to the tip cap the cross-section is scaled by
  // 1 + bead_amplitude sin(2 pi (s - body radius) / bead_wavelength) (|amplitude| < 0.5). With
  // 0 the arm is a generalized cylinder, intrinsically flat, so its disks slide along it; beads
  // give it Gaussian curvature, and its disks map only onto the same place of another arm.
  double bead_amplitude = 0.0;
  double bead_wavelength = 0.55;
};

// The same construction with every arm its own shape, on a body of any size whose lower
// half need not mirror its upper half.
struct ArmsBodyDesign {
  std::vector<ArmShape> arms;
  double body_radius = 1.0;             // equatorial radius of the body
  double body_half_height = 0.6;        // upper half-height
  double body_half_height_below = 0.6;  // lower half-height
  // The equatorial radius at azimuth phi is body_radius (1 + body_ripple cos(body_lobes (phi -
  // pi / body_lobes))): with 0 the body is a surface of revolution; with lobes = the number of
  // evenly spaced arms it bulges between them, and the shape's isometries are the arms'
  // rotations and mirrors only (no continuous symmetry of the body). |body_ripple| < 0.5.
  double body_ripple = 0.0;
  int body_lobes = 5;
};

// The 5-arm body (arms_body(5)) on a body rippled with 5 lobes of amplitude 0.15 between the
// arms, each arm beaded (amplitude 0.3, wavelength 0.55: four beads between the body and the
// tip cap): its isometry group is the dihedral group D5 (rotations by 2 pi k / 5 about z, and
// the 5 mirrors through the vertical planes at azimuths pi k / 5), with no continuous part and
// no intrinsically flat part for a disk to slide on.
ArmsBody arms_body_dihedral(std::uint64_t seed = 1, int target_vertices = 6000);
ArmsBody arms_body(const ArmsBodyDesign& design, std::uint64_t seed, int target_vertices);

// Three thin arms on a small hub (radius 0.1, half-heights 0.08 above and 0.06 below), at
// unequal azimuths (0, 110, 235 degrees) and elevations (25, -15, 35 degrees); made for
// r = 0.4 R, where every geodesic r-disk holds part of the hub or of a tip cap (no arm's
// cylinder is long enough to hold two disks farther apart than 2 r).
// - identical: every arm has half-height 0.10, tip cap 0.14 and length 1.2, so the three
//   tips are intrinsically congruent (the distal parts are rigid copies) and pair discretely.
// - distinct: half-heights 0.06, 0.10 and 0.17 (ratios 1.67 and 1.7), caps 0.08, 0.14, 0.20,
//   lengths 1.1, 1.3, 1.2. A shape with no repeated parts at that scale: the distances
//   around the arms (half their cross-section's perimeter: 0.22, 0.37 and 0.62, or 0.53 r,
//   0.89 r and 1.51 r with r = 0.41 here) differ by 0.15 and 0.26, against epsilon = 0.089
//   (2 sample spacings, 0.22 r), and the hub appears once. Only pieces of one arm's cylinder
//   map onto each other, and those lie within 2 r of each other.
// Tip vertices, tip points and the rigid tip length as for arms_body.
enum class TripodArms { identical, distinct };
ArmsBody tripod(TripodArms arms, std::uint64_t seed = 1, int target_vertices = 6000);

}  // namespace rsym
