#include "io/ply_writer.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "io/output_file.h"
#include "kernels/errors.h"

namespace rsym {

void write_colored_ply(const std::string& path, const TriangleMesh& mesh, const std::vector<std::uint8_t>& rgb) {
  TemporaryOutput temporary(path);
  {
    std::ofstream out(temporary.path(), std::ios::binary);
    if (!out) throw OutputException(path + ": cannot be created");
    out << "ply\nformat binary_little_endian 1.0\ncomment written by rsym\n"
        << "element vertex " << mesh.num_vertices() << "\n"
        << "property float x\nproperty float y\nproperty float z\n"
        << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        << "element face " << mesh.num_faces() << "\n"
        << "property list uchar int vertex_indices\nend_header\n";
    // x86-64 is little-endian, as the header declares.
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const float xyz[3] = {static_cast<float>(mesh.vertices(v, 0)), static_cast<float>(mesh.vertices(v, 1)),
                            static_cast<float>(mesh.vertices(v, 2))};
      out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
      out.write(reinterpret_cast<const char*>(&rgb[3 * v]), 3);
    }
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const unsigned char corners = 3;
      const std::int32_t index[3] = {mesh.faces(f, 0), mesh.faces(f, 1), mesh.faces(f, 2)};
      out.put(static_cast<char>(corners));
      out.write(reinterpret_cast<const char*>(index), sizeof index);
    }
    out.flush();
    if (!out) throw OutputException(path + ": write failed");
  }
  temporary.commit();
}

}  // namespace rsym
