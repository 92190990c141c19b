// Checks that a triangle mesh is a surface rsym can analyse, and orients it consistently.
#pragma once

#include <string>
#include <vector>

#include "kernels/triangle_mesh.h"

namespace rsym {

struct MeshValidationOptions {
  // A face counts as zero-area when its area is below this fraction of (mean edge length)^2.
  double zero_area_fraction = 1e-10;
};

struct MeshValidationResult {
  TriangleMesh mesh;                  // isolated vertices dropped, faces consistently oriented
  std::vector<int> original_vertex;   // for every vertex of `mesh`, its index in the input
  int isolated_vertices_dropped = 0;  // reported to the user as a warning
  int faces_flipped = 0;              // faces reoriented to agree with their neighbours
  int non_manifold_vertices_split = 0;  // vertices whose extra corner fans got their own copy
                                        // (reported as a warning)
  int num_components = 0;
};

// Throws InvalidInputException (message without file name; the caller prefixes it) for:
// no faces, non-finite coordinates, face indices out of range, repeated corners, zero-area
// faces, edges shared by more than two faces, non-orientable surfaces, and zero total area.
// Non-manifold vertices are repaired (split per fan, see non_manifold_vertices_split). Several
// connected components are accepted.
MeshValidationResult validate_and_orient(const TriangleMesh& input,
                                         const MeshValidationOptions& options = {});

}  // namespace rsym
