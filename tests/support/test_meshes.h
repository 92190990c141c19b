// Helpers shared by the kernel tests: generated meshes brought to the engine's scale.
#pragma once

#include <cmath>

#include "kernels/halfedge_mesh.h"
#include "kernels/mesh_validation.h"

namespace rsym::testing {

inline double mesh_area(const TriangleMesh& mesh) { return HalfedgeMesh(mesh).total_area(); }

// Validated, oriented and scaled to total area 100, as prepare_mesh does (paper Section 5).
inline TriangleMesh scaled_to_area_100(const TriangleMesh& input) {
  TriangleMesh mesh = validate_and_orient(input).mesh;
  mesh.vertices *= std::sqrt(100.0 / mesh_area(mesh));
  return mesh;
}

}  // namespace rsym::testing
