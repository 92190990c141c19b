// Files for the read_mesh() tests (test_mesh_reader*.cpp): shapes whose geometry is known
// exactly, written by the tests themselves in every format into a scratch directory, and the
// checks of what read_mesh() gives back.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/mesh_reader.h"

namespace mesh_reader_test {

using Point = std::array<double, 3>;

// A polygon mesh as the test writes it.
struct Shape {
  std::vector<Point> vertices;
  std::vector<std::vector<int>> faces;  // outward counter-clockwise
};

Shape tetrahedron();

// Unit cube made of 6 quads; vertex i sits at (i & 1, (i >> 1) & 1, (i >> 2) & 1).
Shape quad_cube();

// The shape's faces as triangles (fans; the test shapes' polygons are convex).
std::vector<std::array<int, 3>> fan_triangles(const Shape& shape);

// A directory of this process, removed again when the test program exits.
const std::filesystem::path& scratch_directory();

// Writes `bytes` to the scratch file `name` and returns its path.
std::string write_file(const std::string& name, const std::string& bytes);

std::string to_off(const Shape& shape);

// OBJ with CRLF line ends, comments, ignored statements, "v/vt/vn" and "v//vn" corners, and the
// second half of the faces written with negative (relative) indices.
std::string to_obj(const Shape& shape);

// ASCII PLY with the coordinates in shuffled order among other vertex properties (one a list),
// an "edge" element between vertices and faces, and face properties around the index list.
std::string to_ply_ascii(const Shape& shape);

// Binary PLY with as many scalar types as possible; the big-endian variant also uses
// different list types and the "vertex_index" spelling.
std::string to_ply_binary(const Shape& shape, bool big_endian);

std::string to_stl_ascii(const Shape& shape);

// Binary STL whose 80-byte header starts with "solid" (and even names a facet), as some
// exporters write: only the size check can tell it from ASCII.
std::string to_stl_binary(const Shape& shape);

Eigen::Vector3d corner(const rsym::TriangleMesh& mesh, int face, int k);

double total_area(const rsym::TriangleMesh& mesh);

// Positive for a closed mesh oriented outwards, so it also checks that orientation survived.
double signed_volume(const rsym::TriangleMesh& mesh);

struct Expected {
  int vertices;
  int faces;
  double area;
  double volume;
};

void check_geometry(const rsym::MeshReadResult& result, const Expected& expected);

// File-ordered formats keep the vertices exactly (ids and coordinates).
void check_vertices_as_written(const rsym::MeshReadResult& result, const Shape& shape);

// The message read_mesh throws for `path` (fails the test if it throws none).
std::string error_of(const std::string& path);

// The one-line "<path>: <problem>" form, with `problem` in it.
void check_error(const std::string& path, const std::string& problem);

inline const std::string kTetrahedronVertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";

}  // namespace mesh_reader_test
