// The shapes, files and checks of test_mesh_reader_support.h.
#include "test_mesh_reader_support.h"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <Eigen/Geometry>

#include "kernels/errors.h"

namespace mesh_reader_test {

namespace fs = std::filesystem;

Shape tetrahedron() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
          {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
}

Shape quad_cube() {
  Shape cube;
  for (int i = 0; i < 8; ++i)
    cube.vertices.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  cube.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return cube;
}

std::vector<std::array<int, 3>> fan_triangles(const Shape& shape) {
  std::vector<std::array<int, 3>> triangles;
  for (const auto& face : shape.faces) {
    for (size_t i = 1; i + 1 < face.size(); ++i)
      triangles.push_back({face[0], face[i], face[i + 1]});
  }
  return triangles;
}

namespace {

// Removes its directory again when the test program exits.
class ScratchDirectory {
 public:
  ScratchDirectory()
      : path_(fs::temp_directory_path() / ("rsym_test_mesh_reader_" + std::to_string(getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDirectory() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

const fs::path& scratch_directory() {
  static const ScratchDirectory directory;
  return directory.path();
}

std::string write_file(const std::string& name, const std::string& bytes) {
  const fs::path path = scratch_directory() / name;
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  REQUIRE(out.good());
  return path.string();
}

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

}  // namespace

std::string to_off(const Shape& shape) {
  std::string text = "OFF\n# written by the mesh reader test\n" +
                     std::to_string(shape.vertices.size()) + " " +
                     std::to_string(shape.faces.size()) + " 0\n";
  for (const Point& p : shape.vertices)
    text += number(p[0]) + " " + number(p[1]) + " " + number(p[2]) + "\n";
  for (const auto& face : shape.faces) {
    text += std::to_string(face.size());
    for (int v : face) text += " " + std::to_string(v);
    text += "\n";
  }
  return text;
}

std::string to_obj(const Shape& shape) {
  std::string text = "# test OBJ\r\nmtllib test.mtl\r\no shape\r\n";
  for (size_t i = 0; i < shape.vertices.size(); ++i) {
    const Point& p = shape.vertices[i];
    text += "v " + number(p[0]) + " " + number(p[1]) + " " + number(p[2]) + (i % 2 ? " 1.0" : "") +
            "  # vertex " + std::to_string(i + 1) + "\r\n";
  }
  text += "vt 0 0\r\nvt 1 0\r\nvn 0 0 1\r\ng group\r\nusemtl material\r\ns off\r\n";
  const int vertex_count = static_cast<int>(shape.vertices.size());
  for (size_t f = 0; f < shape.faces.size(); ++f) {
    text += "f";
    for (int v : shape.faces[f]) {
      if (f < shape.faces.size() / 2) {
        text += " " + std::to_string(v + 1) + (f % 2 ? "/1/1" : "//1");
      } else {
        text += " " + std::to_string(v - vertex_count) + "/2";
      }
    }
    text += "\r\n";
  }
  return text;
}

std::string to_ply_ascii(const Shape& shape) {
  std::string text =
      "ply\nformat ascii 1.0\ncomment written by the mesh reader test\n"
      "element vertex " +
      std::to_string(shape.vertices.size()) +
      "\n"
      "property uchar red\nproperty float z\nproperty list uchar float texture\n"
      "property double x\nproperty short quality\nproperty float y\n"
      "element edge 2\nproperty int vertex1\nproperty int vertex2\n"
      "element face " +
      std::to_string(shape.faces.size()) +
      "\n"
      "property uchar flags\nproperty list uchar int vertex_indices\n"
      "property list uchar float texcoord\nend_header\n";
  for (const Point& p : shape.vertices) {
    text += "255 " + number(p[2]) + " 2 0.25 0.75 " + number(p[0]) + " -7 " + number(p[1]) + "\n";
  }
  text += "0 1\n1 2\n";
  for (const auto& face : shape.faces) {
    text += "3 " + std::to_string(face.size());
    for (int v : face) text += " " + std::to_string(v);
    text += " 2 0.5 0.5\n";
  }
  return text;
}

namespace {

// Appends scalars in a chosen byte order.
class ByteWriter {
 public:
  explicit ByteWriter(bool big_endian) : big_endian_(big_endian) {}
  template <class T>
  void put(T value) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    const std::uint16_t probe = 1;
    const bool host_little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
    if (big_endian_ == host_little) std::reverse(bytes, bytes + sizeof(T));
    bytes_.append(reinterpret_cast<const char*>(bytes), sizeof(T));
  }
  std::string& bytes() { return bytes_; }

 private:
  bool big_endian_;
  std::string bytes_;
};

}  // namespace

std::string to_ply_binary(const Shape& shape, bool big_endian) {
  std::string header =
      std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
      " 1.0\ncomment written by the mesh reader test\n"
      "element vertex " +
      std::to_string(shape.vertices.size()) +
      "\n"
      "property int8 flag\nproperty float32 y\nproperty uint16 u\nproperty double z\n"
      "property list uint8 float32 texture\nproperty float x\nproperty uint32 id\n"
      "property int16 quality\n"
      "element edge 2\nproperty int vertex1\nproperty int32 vertex2\nproperty uchar tag\n"
      "element face " +
      std::to_string(shape.faces.size()) +
      "\n"
      "property char flags\n" +
      (big_endian ? "property list ushort uint vertex_index\n"
                  : "property list uchar int vertex_indices\n") +
      "property list uint8 int16 extra\nend_header\n";
  ByteWriter writer(big_endian);
  writer.bytes() = header;
  for (const Point& p : shape.vertices) {
    writer.put<std::int8_t>(-3);
    writer.put<float>(static_cast<float>(p[1]));
    writer.put<std::uint16_t>(65000);
    writer.put<double>(p[2]);
    writer.put<std::uint8_t>(2);
    writer.put<float>(0.25f);
    writer.put<float>(0.75f);
    writer.put<float>(static_cast<float>(p[0]));
    writer.put<std::uint32_t>(4000000000u);
    writer.put<std::int16_t>(-7);
  }
  for (int edge = 0; edge < 2; ++edge) {
    writer.put<std::int32_t>(edge);
    writer.put<std::int32_t>(edge + 1);
    writer.put<std::uint8_t>(9);
  }
  for (const auto& face : shape.faces) {
    writer.put<std::int8_t>(1);
    if (big_endian) {
      writer.put<std::uint16_t>(static_cast<std::uint16_t>(face.size()));
      for (int v : face) writer.put<std::uint32_t>(static_cast<std::uint32_t>(v));
    } else {
      writer.put<std::uint8_t>(static_cast<std::uint8_t>(face.size()));
      for (int v : face) writer.put<std::int32_t>(v);
    }
    writer.put<std::uint8_t>(1);
    writer.put<std::int16_t>(-1);
  }
  return writer.bytes();
}

std::string to_stl_ascii(const Shape& shape) {
  std::string text = "solid test\n";
  for (const auto& triangle : fan_triangles(shape)) {
    text += "  facet normal 0 0 0\n    outer loop\n";
    for (int v : triangle) {
      const Point& p = shape.vertices[v];
      text += "      vertex " + number(p[0]) + " " + number(p[1]) + " " + number(p[2]) + "\n";
    }
    text += "    endloop\n  endfacet\n";
  }
  return text + "endsolid test\n";
}

std::string to_stl_binary(const Shape& shape) {
  const auto triangles = fan_triangles(shape);
  ByteWriter writer(false);
  std::string header = "solid binary header; facet";
  header.resize(80, ' ');
  writer.bytes() = header;
  writer.put<std::uint32_t>(static_cast<std::uint32_t>(triangles.size()));
  for (const auto& triangle : triangles) {
    for (int axis = 0; axis < 3; ++axis) writer.put<float>(0.0f);
    for (int v : triangle) {
      for (int axis = 0; axis < 3; ++axis)
        writer.put<float>(static_cast<float>(shape.vertices[v][axis]));
    }
    writer.put<std::uint16_t>(0);
  }
  return writer.bytes();
}

Eigen::Vector3d corner(const rsym::TriangleMesh& mesh, int face, int k) {
  return mesh.vertices.row(mesh.faces(face, k)).transpose();
}

double total_area(const rsym::TriangleMesh& mesh) {
  double area = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    area += 0.5 * (corner(mesh, f, 1) - corner(mesh, f, 0))
                      .cross(corner(mesh, f, 2) - corner(mesh, f, 0))
                      .norm();
  }
  return area;
}

double signed_volume(const rsym::TriangleMesh& mesh) {
  double volume = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    volume += corner(mesh, f, 0).dot(corner(mesh, f, 1).cross(corner(mesh, f, 2))) / 6;
  }
  return volume;
}

void check_geometry(const rsym::MeshReadResult& result, const Expected& expected) {
  CHECK(result.mesh.num_vertices() == expected.vertices);
  CHECK(result.mesh.num_faces() == expected.faces);
  CHECK(total_area(result.mesh) == Approx(expected.area).epsilon(1e-12));
  CHECK(signed_volume(result.mesh) == Approx(expected.volume).epsilon(1e-12));
  for (int f = 0; f < result.mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      CHECK(result.mesh.faces(f, k) >= 0);
      CHECK(result.mesh.faces(f, k) < result.mesh.num_vertices());
    }
  }
}

void check_vertices_as_written(const rsym::MeshReadResult& result, const Shape& shape) {
  REQUIRE(result.mesh.num_vertices() == static_cast<int>(shape.vertices.size()));
  for (size_t v = 0; v < shape.vertices.size(); ++v) {
    for (int axis = 0; axis < 3; ++axis)
      CHECK(result.mesh.vertices(v, axis) == shape.vertices[v][axis]);
  }
}

std::string error_of(const std::string& path) {
  try {
    rsym::read_mesh(path);
  } catch (const rsym::InvalidInputException& error) {
    return error.what();
  }
  FAIL("read_mesh(" << path << ") did not throw");
  return {};
}

void check_error(const std::string& path, const std::string& problem) {
  const std::string message = error_of(path);
  INFO("message: " << message);
  CHECK(message.rfind(path + ": ", 0) == 0);
  CHECK(message.find(problem) != std::string::npos);
  CHECK(message.find('\n') == std::string::npos);
  CHECK(message.find('\r') == std::string::npos);
}

}  // namespace mesh_reader_test
