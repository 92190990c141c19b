// Mesh preparation (paper, Section 5): validation, scaling to total area 100 and optional
// uniform remeshing, keeping the maps between processed and input vertices so results can
// be reported on the user's own vertex ids (the benchmark's ground truth uses them).
#pragma once

#include <vector>

#include "kernels/triangle_mesh.h"

namespace rsym {

struct MeshPreparationOptions {
  double target_area = 100.0;     // the paper normalises every surface to area 100
  double remesh_edge_length = 0;  // 0 keeps the input triangles; > 0: CGAL isotropic
                                  // remeshing to this edge length (in area-100 units)
  int max_faces = 400000;         // cap on the remeshed face count: the edge length is raised
                                  // until the estimate 4 A / (sqrt(3) L^2) fits under it
  int remesh_iterations = 5;      // iterations of CGAL::isotropic_remeshing
};

struct PreparedMesh {
  TriangleMesh mesh;                           // validated, oriented, scaled (and remeshed)
  double area_scale = 1;                       // linear factor applied to input coordinates
  std::vector<int> input_vertex;               // per processed vertex: nearest input vertex
  std::vector<int> nearest_processed_vertex;   // per input vertex: nearest processed vertex
  int isolated_vertices_dropped = 0;
  int faces_flipped = 0;
  int non_manifold_vertices_split = 0;         // kernels/mesh_validation.h
  int num_components = 0;
  double remesh_edge_length_used = 0;          // 0 when not remeshed
};

// Throws InvalidInputException (one line, without the file name) when the mesh cannot be used.
PreparedMesh prepare_mesh(const TriangleMesh& input, const MeshPreparationOptions& options);

}  // namespace rsym
