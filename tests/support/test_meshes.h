// Helpers shared by the kernel tests: generated meshes brought to the engine's scale.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>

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

// Writes `mesh` as an ASCII OFF file (full double precision), the input of command tests.
inline void write_off(const std::filesystem::path& path, const TriangleMesh& mesh) {
  std::ofstream out(path);
  out << "OFF\n" << mesh.num_vertices() << ' ' << mesh.num_faces() << " 0\n";
  out.precision(17);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    out << mesh.vertices(v, 0) << ' ' << mesh.vertices(v, 1) << ' ' << mesh.vertices(v, 2) << '\n';
  for (int f = 0; f < mesh.num_faces(); ++f)
    out << "3 " << mesh.faces(f, 0) << ' ' << mesh.faces(f, 1) << ' ' << mesh.faces(f, 2) << '\n';
}

}  // namespace rsym::testing
