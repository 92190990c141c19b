// Binary PLY output of a mesh with per-vertex properties (colours and scalar fields), for
// viewing and using fields in MeshLab, Open3D, trimesh or plyfile.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "kernels/triangle_mesh.h"

namespace rsym {

// One scalar vertex property: its name and V values of one PLY type (uchar, int or float).
struct PlyVertexProperty {
  std::string name;
  std::variant<std::vector<std::uint8_t>, std::vector<std::int32_t>, std::vector<float>> values;
};

// mesh: V x 3 / F x 3; properties: each with V values, written after x, y, z (float) in the
// given order. Written to a temporary (io/output_file.h) and renamed, so a failed write leaves nothing. Throws
// OutputException; std::invalid_argument when a property does not have V values.
void write_ply(const std::string& path, const TriangleMesh& mesh, const std::vector<PlyVertexProperty>& properties,
               const std::vector<std::string>& comments = {});

// The red, green and blue properties (uchar) of 3 V bytes (r, g, b per vertex).
std::vector<PlyVertexProperty> rgb_properties(const std::vector<std::uint8_t>& rgb);

// mesh with per-vertex colours only: write_ply(path, mesh, rgb_properties(rgb)).
void write_colored_ply(const std::string& path, const TriangleMesh& mesh, const std::vector<std::uint8_t>& rgb);

}  // namespace rsym
