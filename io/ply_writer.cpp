#include "io/ply_writer.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "io/output_file.h"
#include "kernels/errors.h"

namespace rsym {
namespace {

const char* ply_type(const PlyVertexProperty& property) {
  static const char* names[] = {"uchar", "int", "float"};
  return names[property.values.index()];
}

std::size_t value_count(const PlyVertexProperty& property) {
  return std::visit([](const auto& values) { return values.size(); }, property.values);
}

// Appends value v of `property` to `out` in its binary form (x86-64 is little-endian, as the
// header declares).
void write_value(std::ostream& out, const PlyVertexProperty& property, int v) {
  std::visit([&](const auto& values) { out.write(reinterpret_cast<const char*>(&values[v]), sizeof values[v]); },
             property.values);
}

}  // namespace

std::vector<PlyVertexProperty> rgb_properties(const std::vector<std::uint8_t>& rgb) {
  std::vector<PlyVertexProperty> out;
  const char* names[] = {"red", "green", "blue"};
  for (int c = 0; c < 3; ++c) {
    std::vector<std::uint8_t> channel(rgb.size() / 3);
    for (std::size_t v = 0; v < channel.size(); ++v) channel[v] = rgb[3 * v + c];
    out.push_back({names[c], std::move(channel)});
  }
  return out;
}

void write_ply(const std::string& path, const TriangleMesh& mesh, const std::vector<PlyVertexProperty>& properties,
               const std::vector<std::string>& comments) {
  for (const PlyVertexProperty& property : properties)
    if (value_count(property) != static_cast<std::size_t>(mesh.num_vertices()))
      throw std::invalid_argument("write_ply: property " + property.name + " has " +
                                  std::to_string(value_count(property)) + " values for " +
                                  std::to_string(mesh.num_vertices()) + " vertices");
  TemporaryOutput temporary(path);
  {
    std::ofstream out(temporary.path(), std::ios::binary);
    if (!out) throw OutputException(path + ": cannot be created");
    out << "ply\nformat binary_little_endian 1.0\ncomment written by rsym\n";
    for (const std::string& comment : comments) out << "comment " << comment << "\n";
    out << "element vertex " << mesh.num_vertices() << "\n"
        << "property float x\nproperty float y\nproperty float z\n";
    for (const PlyVertexProperty& property : properties)
      out << "property " << ply_type(property) << " " << property.name << "\n";
    out << "element face " << mesh.num_faces() << "\n"
        << "property list uchar int vertex_indices\nend_header\n";
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const float xyz[3] = {static_cast<float>(mesh.vertices(v, 0)), static_cast<float>(mesh.vertices(v, 1)),
                            static_cast<float>(mesh.vertices(v, 2))};
      out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
      for (const PlyVertexProperty& property : properties) write_value(out, property, v);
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

void write_colored_ply(const std::string& path, const TriangleMesh& mesh, const std::vector<std::uint8_t>& rgb) {
  write_ply(path, mesh, rgb_properties(rgb));
}

}  // namespace rsym
