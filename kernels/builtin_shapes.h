// The catalogue of built-in test shapes, by name: the analytic primitives
// (kernels/primitive_shapes.h) and the arms bodies (kernels/arms_body.h) with the parameters
// the command line's built-in inputs use.
#pragma once

#include <string>
#include <vector>

#include "kernels/triangle_mesh.h"

namespace rsym {

struct ShapeInfo {
  std::string name;
  std::string description;
};

// "sphere", "plane", "cylinder", "torus", "ellipsoid-revolution", "ellipsoid-triaxial",
// "cube", "wavy-sheet", "bumpy-sphere", "arms" (k = 5 straight), "arms-bent" (k = 5, each
// arm its own pose: bends 0.3, -0.45, 0.6, -0.75, 0.9 rad), "tripod" and "tripod-distinct"
// (tripod, identical and distinct arms).
std::vector<ShapeInfo> builtin_shapes();

// Default parameters of each generator; target_vertices <= 0 picks the shape's default
// (4000-8000). Unknown name: std::invalid_argument listing the valid names.
TriangleMesh make_builtin_shape(const std::string& name, int target_vertices = 0);

// The bend angles used by "arms-bent".
std::vector<double> builtin_arm_bend_angles();

}  // namespace rsym
