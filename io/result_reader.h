// Reading back parts of an rsym results file (docs/FORMAT.md) that several commands need.
#pragma once

#include "io/hdf5_file.h"
#include "kernels/triangle_mesh.h"

namespace rsym {

// The processed mesh: /mesh/vertices (V x 3) and /mesh/faces (F x 3). Throws
// InvalidInputException ("FILE: problem") when either is missing or not 3 columns wide.
TriangleMesh read_result_mesh(const Hdf5Reader& file);

}  // namespace rsym
