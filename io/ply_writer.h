// Binary PLY output of a mesh with per-vertex colours, for viewing fields in MeshLab.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kernels/triangle_mesh.h"

namespace rsym {

// mesh: V x 3 / F x 3; rgb: 3 V bytes (red, green, blue per vertex). Written to a temporary (io/output_file.h) and
// renamed, so a failed write leaves nothing. Throws OutputException.
void write_colored_ply(const std::string& path, const TriangleMesh& mesh, const std::vector<std::uint8_t>& rgb);

}  // namespace rsym
