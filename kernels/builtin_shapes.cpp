#include "kernels/builtin_shapes.h"

#include <functional>
#include <stdexcept>

#include "kernels/arms_body.h"
#include "kernels/primitive_shapes.h"

namespace rsym {

namespace {
struct Builtin {
  ShapeInfo info;
  int default_target;
  std::function<TriangleMesh(int)> make;
};
const std::vector<Builtin>& builtins() {
  static const std::vector<Builtin> list = {
      {{"sphere", "Constant curvature: every disk maps onto every other (3-slippable everywhere)."},
       5000, [](int n) { return icosphere(1.0, n); }},
      {{"plane", "Flat patch with boundary: interior disks are 3-slippable."},
       5000, [](int n) { return plane_patch(2.0, 1.0, n); }},
      {{"cylinder", "Open tube: intrinsically flat, extrinsically curved (analysis must be intrinsic)."},
       5000, [](int n) { return cylinder(0.5, 2.0, n); }},
      {{"torus", "1-slippable: only the rotation about the axis (and mirrors) is an isometry."},
       6000, [](int n) { return torus(1.0, 0.35, n); }},
      {{"ellipsoid-revolution", "Ellipsoid of revolution (a == b): 1-slippable about its axis."},
       5000, [](int n) { return ellipsoid(1.0, 1.0, 0.6, n); }},
      {{"ellipsoid-triaxial", "Triaxial ellipsoid: 0-slippable, only discrete mirror symmetries."},
       5000, [](int n) { return ellipsoid(1.2, 0.9, 0.6, n); }},
      {{"cube", "Flat faces are 3-slippable; edges and corners break it (discrete symmetries)."},
       5000, [](int n) { return cube(1.0, n); }},
      {{"wavy-sheet", "Developable sinusoidal sheet: intrinsically flat, extrinsically curved."},
       5000, [](int n) { return wavy_sheet(2.0, 1.0, 0.1, 1.0, n); }},
      // 120 bumps of angular width 0.12 (about r/5 at r = 0.3 R): detail below the scale r,
      // which the paper (Section 5.2) says makes points 0-slippable. Broad bumps (width ~ r)
      // would leave near-isometries below the discretization floor, so hardly any point
      // would be 0-slippable.
      {{"bumpy-sphere", "Random smooth bumps finer than r on a sphere: 0-slippable, no continuous symmetry."},
       12000, [](int n) { return bumpy_sphere(1.0, 120, 0.05, 1, n, 0.12); }},
      // Coarse frequency 7: a disk of r = 0.1 R holds about five cone points, so few hold only
      // two (whose joining geodesic is the mirror line of a local reflection; docs/DISCRETE.md).
      {{"polyhedron-dihedral", "Flat faces between cone points of random D5-symmetric deficits: isometry group D5, nothing else."},
       12000, [](int n) { return dihedral_polyhedron(7, 0.2, 1, n); }},
      {{"arms", "Body with 5 identical straight arms: 0-slippable tips pair discretely."},
       6000, [](int n) { return arms_body(5, 1, n).mesh; }},
      {{"arms-bent", "5 identical arms each bent into its own pose: tips stay intrinsically congruent."},
       6000, [](int n) { return arms_body(5, 1, n, builtin_arm_bend_angles()).mesh; }},
      {{"arms-dihedral", "5 identical beaded arms on a body with 5 lobes: isometry group D5, no continuous symmetry."},
       12000, [](int n) { return arms_body_dihedral(1, n).mesh; }},
      {{"tripod", "3 identical thin arms on a small hub (for r = 0.4 R): the tips pair discretely."},
       6000, [](int n) { return tripod(TripodArms::identical, 1, n).mesh; }},
      {{"tripod-distinct", "3 thin arms of distinct thickness on a small hub: no repeated parts at r = 0.4 R."},
       6000, [](int n) { return tripod(TripodArms::distinct, 1, n).mesh; }},
  };
  return list;
}
}  // namespace

std::vector<double> builtin_arm_bend_angles() { return {0.3, -0.45, 0.6, -0.75, 0.9}; }

std::vector<ShapeInfo> builtin_shapes() {
  std::vector<ShapeInfo> out;
  for (const auto& b : builtins()) out.push_back(b.info);
  return out;
}

TriangleMesh make_builtin_shape(const std::string& name, int target_vertices) {
  for (const auto& b : builtins())
    if (b.info.name == name) return b.make(target_vertices > 0 ? target_vertices : b.default_target);
  std::string names;
  for (const auto& b : builtins()) names += (names.empty() ? "" : ", ") + b.info.name;
  throw std::invalid_argument("unknown builtin shape '" + name + "'; valid names: " + names);
}

}  // namespace rsym
