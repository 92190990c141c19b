// Tests of read_mesh() on files it must read: every file is written by the test itself into a
// scratch directory, so the geometry each format must reproduce is known exactly.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "io/mesh_reader.h"
#include "test_mesh_reader_support.h"
#include "tests/support/test_paths.h"

using namespace mesh_reader_test;
namespace fs = std::filesystem;

TEST_CASE("mesh_reader: a tetrahedron reads back the same from every format", "[io][mesh_reader]") {
  const Shape shape = tetrahedron();
  const Expected expected{4, 4, 1.5 + std::sqrt(3.0) / 2, 1.0 / 6};
  struct Case {
    std::string file;
    std::string content;
    std::string format;
  };
  const std::vector<Case> cases = {
      {"tetra.off", to_off(shape), "off"},
      {"tetra.obj", to_obj(shape), "obj"},
      {"tetra.ply", to_ply_ascii(shape), "ply-ascii"},
      {"tetra_le.ply", to_ply_binary(shape, false), "ply-binary-le"},
      {"tetra_be.ply", to_ply_binary(shape, true), "ply-binary-be"},
      {"tetra_ascii.stl", to_stl_ascii(shape), "stl-ascii"},
      {"tetra_binary.stl", to_stl_binary(shape), "stl-binary"},
  };
  for (const Case& c : cases) {
    SECTION(c.format) {
      const rsym::MeshReadResult result = rsym::read_mesh(write_file(c.file, c.content));
      CHECK(result.format == c.format);
      CHECK(result.polygons_triangulated == 0);
      check_geometry(result, expected);
      if (c.format.rfind("stl", 0) != 0) {
        check_vertices_as_written(result, shape);
        for (int f = 0; f < 4; ++f) {
          for (int k = 0; k < 3; ++k) CHECK(result.mesh.faces(f, k) == shape.faces[f][k]);
        }
      }
    }
  }
}

TEST_CASE("mesh_reader: a quad cube reads back the same from every format", "[io][mesh_reader]") {
  const Shape shape = quad_cube();
  const Expected expected{8, 12, 6.0, 1.0};
  struct Case {
    std::string file;
    std::string content;
    std::string format;
    int polygons;
  };
  const std::vector<Case> cases = {
      {"cube.off", to_off(shape), "off", 6},
      {"cube.obj", to_obj(shape), "obj", 6},
      {"cube.ply", to_ply_ascii(shape), "ply-ascii", 6},
      {"cube_le.ply", to_ply_binary(shape, false), "ply-binary-le", 6},
      {"cube_be.ply", to_ply_binary(shape, true), "ply-binary-be", 6},
      {"cube_ascii.stl", to_stl_ascii(shape), "stl-ascii", 0},
      {"cube_binary.stl", to_stl_binary(shape), "stl-binary", 0},
  };
  for (const Case& c : cases) {
    SECTION(c.format) {
      const rsym::MeshReadResult result = rsym::read_mesh(write_file(c.file, c.content));
      CHECK(result.format == c.format);
      CHECK(result.polygons_triangulated == c.polygons);
      check_geometry(result, expected);
      if (c.polygons > 0) {
        check_vertices_as_written(result, shape);
        // Each quad becomes two consecutive triangles using only its own corners.
        for (int quad = 0; quad < 6; ++quad) {
          for (int half = 0; half < 2; ++half) {
            for (int k = 0; k < 3; ++k) {
              const int v = result.mesh.faces(2 * quad + half, k);
              const auto& corners = shape.faces[quad];
              CHECK(std::find(corners.begin(), corners.end(), v) != corners.end());
            }
          }
        }
      }
    }
  }
}

TEST_CASE("mesh_reader: STL corners merge by first occurrence into a connected mesh",
          "[io][mesh_reader]") {
  const Shape shape = tetrahedron();
  const std::vector<std::pair<std::string, std::string>> files = {
      {"merge_ascii.stl", to_stl_ascii(shape)}, {"merge_binary.stl", to_stl_binary(shape)}};
  for (const auto& [file, content] : files) {
    const rsym::MeshReadResult result = rsym::read_mesh(write_file(file, content));
    // Facet 0 is (0 2 1), facet 1 (0 1 3): first occurrences are 0, 2, 1, 3.
    const std::vector<int> first_occurrence = {0, 2, 1, 3};
    REQUIRE(result.mesh.num_vertices() == 4);
    for (int v = 0; v < 4; ++v) {
      for (int axis = 0; axis < 3; ++axis) {
        CHECK(result.mesh.vertices(v, axis) == shape.vertices[first_occurrence[v]][axis]);
      }
    }
    CHECK(result.mesh.faces.row(0) == Eigen::RowVector3i(0, 1, 2));
    CHECK(result.mesh.faces.row(1) == Eigen::RowVector3i(0, 2, 3));
  }
}

TEST_CASE("mesh_reader: a non-convex planar hexagon is ear-clipped into 4 inner triangles",
          "[io][mesh_reader]") {
  // An L of area 3 in the plane z = 0, starting at the corner (2, 1) from which a fan would
  // produce a triangle outside the L (and one with reversed orientation).
  const std::vector<Eigen::Vector3d> flat = {{2, 1, 0}, {1, 1, 0}, {1, 2, 0},
                                             {0, 2, 0}, {0, 0, 0}, {2, 0, 0}};
  // Tilted and moved off the origin, so the best-fit plane is not a coordinate plane.
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d offset(10, -4, 3);
  Shape shape;
  for (const auto& p : flat) {
    const Eigen::Vector3d q = rotation * p + offset;
    shape.vertices.push_back({q.x(), q.y(), q.z()});
  }
  shape.faces = {{0, 1, 2, 3, 4, 5}};
  const Eigen::Vector3d polygon_normal = rotation * Eigen::Vector3d::UnitZ();

  const std::vector<std::pair<std::string, std::string>> files = {{"l_shape.off", to_off(shape)},
                                                                  {"l_shape.obj", to_obj(shape)}};
  for (const auto& [file, content] : files) {
    const rsym::MeshReadResult result = rsym::read_mesh(write_file(file, content));
    REQUIRE(result.mesh.num_faces() == 4);
    CHECK(result.polygons_triangulated == 1);
    double area = 0;
    for (int f = 0; f < 4; ++f) {
      const Eigen::Vector3d a = corner(result.mesh, f, 0), b = corner(result.mesh, f, 1),
                            c = corner(result.mesh, f, 2);
      const Eigen::Vector3d doubled_area_vector = (b - a).cross(c - a);
      // Same orientation as the polygon and a real triangle.
      CHECK(doubled_area_vector.dot(polygon_normal) > 1e-6);
      area += 0.5 * doubled_area_vector.norm();
      // Inside the L: the centroid, rotated back into the plane, avoids the missing square.
      const Eigen::Vector3d centroid = rotation.transpose() * ((a + b + c) / 3 - offset);
      CHECK_FALSE((centroid.x() > 1 && centroid.y() > 1));
    }
    CHECK(area == Approx(3.0).epsilon(1e-12));
  }
}

TEST_CASE("mesh_reader: a non-convex quad is split along its inner diagonal", "[io][mesh_reader]") {
  // A dart: the reflex corner (1, 1) must be on the diagonal.
  const std::string path =
      write_file("dart.obj", "v 0 0 0\nv 2 1 0\nv 0 2 0\nv 1 1 0\nf 1 2 3 4\n");
  const rsym::MeshReadResult result = rsym::read_mesh(path);
  REQUIRE(result.mesh.num_faces() == 2);
  CHECK(total_area(result.mesh) == Approx(1.0));
  for (int f = 0; f < 2; ++f) {
    const Eigen::Vector3d normal =
        (corner(result.mesh, f, 1) - corner(result.mesh, f, 0))
            .cross(corner(result.mesh, f, 2) - corner(result.mesh, f, 0));
    CHECK(normal.z() > 0);
    const auto row = result.mesh.faces.row(f);
    CHECK((row.array() == 3).any());
    CHECK((row.array() == 1).any());
  }
}

TEST_CASE("mesh_reader: OFF variants and layout freedom", "[io][mesh_reader]") {
  SECTION("counts on the OFF line, comments, CRLF, blank lines") {
    const std::string path = write_file(
        "inline_header.off", "OFF 4 4 6 # counts here\r\n\r\n# a comment\r\n" +
                                 std::string("0 0 0\r\n1 0 0 # trailing\r\n0 1 0\r\n0 0 1\r\n") +
                                 "3 0 2 1\r\n3 0 1 3\r\n3 0 3 2\r\n3 1 2 3\r\n");
    const auto result = rsym::read_mesh(path);
    check_geometry(result, {4, 4, 1.5 + std::sqrt(3.0) / 2, 1.0 / 6});
  }
  SECTION("COFF with colour columns on vertices and faces") {
    const std::string path =
        write_file("colours.off",
                   "COFF\n4 4 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n"
                   "0 0 1 9 9 9 255\n3 0 2 1 1 0 0\n3 0 1 3 0 1 0\n3 0 3 2\n3 1 2 3\n");
    check_geometry(rsym::read_mesh(path), {4, 4, 1.5 + std::sqrt(3.0) / 2, 1.0 / 6});
  }
  SECTION("NOFF with normals") {
    const std::string path =
        write_file("normals.off",
                   "NOFF\n4 4 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n0 0 1 0 0 1\n"
                   "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    check_geometry(rsym::read_mesh(path), {4, 4, 1.5 + std::sqrt(3.0) / 2, 1.0 / 6});
  }
  SECTION("faces with repeated corners are kept as written") {
    const std::string path =
        write_file("repeated.off", "OFF\n4 2 0\n" + kTetrahedronVertices + "3 0 1 1\n3 0 1 2\n");
    const auto result = rsym::read_mesh(path);
    REQUIRE(result.mesh.num_faces() == 2);
    CHECK(result.mesh.faces.row(0) == Eigen::RowVector3i(0, 1, 1));
  }
  SECTION("the extension decides when the content is not conclusive") {
    const std::string path =
        write_file("no_keyword.off", "4 1 0\n" + kTetrahedronVertices + "3 0 1 2\n");
    CHECK(rsym::read_mesh(path).format == "off");
  }
  SECTION("content wins over a wrong extension") {
    const std::string path = write_file("really_off.stl", to_off(tetrahedron()));
    CHECK(rsym::read_mesh(path).format == "off");
    const std::string ply = write_file("really_ply.obj", to_ply_binary(tetrahedron(), true));
    CHECK(rsym::read_mesh(ply).format == "ply-binary-be");
    const std::string obj = write_file("obj_without_extension", to_obj(tetrahedron()));
    CHECK(rsym::read_mesh(obj).format == "obj");
  }
}

TEST_CASE("mesh_reader: OBJ negative indices refer to the vertices defined so far",
          "[io][mesh_reader]") {
  const std::string path = write_file(
      "relative.obj",
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -1 -2\nv 0 0 1\nf -4 -3 -1\nf 1/1 4/1 3/1\nf 2 -2 4\n");
  const auto result = rsym::read_mesh(path);
  REQUIRE(result.mesh.num_faces() == 4);
  CHECK(result.mesh.faces.row(0) == Eigen::RowVector3i(0, 2, 1));
  CHECK(result.mesh.faces.row(1) == Eigen::RowVector3i(0, 1, 3));
  CHECK(result.mesh.faces.row(3) == Eigen::RowVector3i(1, 2, 3));
  check_geometry(result, {4, 4, 1.5 + std::sqrt(3.0) / 2, 1.0 / 6});
}

// ---------------------------------------------------------------------------------------------
// Real data sets, when this checkout has them next to it.

namespace {

// The vertex and face counts on an OFF file's header line.
std::pair<int, int> off_header_counts(const std::string& path) {
  std::ifstream in(path);
  std::string keyword;
  int vertices = -1, faces = -1;
  in >> keyword >> vertices >> faces;
  return {vertices, faces};
}

}  // namespace

TEST_CASE("mesh_reader: real OFF files match their headers", "[io][mesh_reader][data]") {
  for (const char* relative : {"../shared/datasets/watertight/Meshes/121.off",
                               "../shared/datasets/tosca_isometric/vtx_5k/cat0.off",
                               "../shared/datasets/kids/0001.null.0.off"}) {
    const std::string path = std::string(rsym_test::source_dir()) + "/" + relative;
    if (!fs::exists(path)) {
      WARN("skipped, not present: " << path);
      continue;
    }
    const auto [vertices, faces] = off_header_counts(path);
    const auto start = std::chrono::steady_clock::now();
    const rsym::MeshReadResult result = rsym::read_mesh(path);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    INFO(path << " read in " << seconds << " s");
    CHECK(result.format == "off");
    CHECK(result.mesh.num_vertices() == vertices);
    CHECK(result.mesh.num_faces() == faces);
    CHECK(result.polygons_triangulated == 0);
    CHECK(total_area(result.mesh) > 0);  // the read time is reported, not checked (bench/ measures speed)
  }
}

// ---------------------------------------------------------------------------------------------
// Byte order marks, line ends, large coordinates, binary STL padding.

namespace {

const Expected kTetrahedron{4, 4, 1.5 + std::sqrt(3.0) / 2, 1.0 / 6};

// `text` with every line end ("\n" or "\r\n") replaced by `line_end`; for a binary PLY only
// its header (up to and including "end_header") is text.
std::string with_line_ends(const std::string& text, const std::string& line_end,
                           bool header_only = false) {
  const size_t text_end =
      header_only ? text.find("end_header\n") + std::string("end_header\n").size() : text.size();
  std::string converted;
  for (size_t i = 0; i < text_end; ++i) {
    if (text[i] == '\r' && i + 1 < text_end && text[i + 1] == '\n') continue;
    if (text[i] == '\n') {
      converted += line_end;
    } else {
      converted += text[i];
    }
  }
  return converted + text.substr(text_end);
}

struct TextCase {
  std::string file;
  std::string content;
  std::string format;
};

// The tetrahedron in every format with a text part, with `line_end` as its line end.
std::vector<TextCase> text_cases(const std::string& line_end) {
  const Shape shape = tetrahedron();
  return {
      {"tetra.off", with_line_ends(to_off(shape), line_end), "off"},
      {"tetra.obj", with_line_ends(to_obj(shape), line_end), "obj"},
      {"tetra.ply", with_line_ends(to_ply_ascii(shape), line_end), "ply-ascii"},
      {"tetra_le.ply", with_line_ends(to_ply_binary(shape, false), line_end, true),
       "ply-binary-le"},
      {"tetra_be.ply", with_line_ends(to_ply_binary(shape, true), line_end, true),
       "ply-binary-be"},
      {"tetra_ascii.stl", with_line_ends(to_stl_ascii(shape), line_end), "stl-ascii"},
  };
}

void check_tetrahedron(const rsym::MeshReadResult& result, const std::string& format) {
  CHECK(result.format == format);
  check_geometry(result, kTetrahedron);
  if (format.rfind("stl", 0) != 0) check_vertices_as_written(result, tetrahedron());
}

}  // namespace

TEST_CASE("mesh_reader: a UTF-8 byte order mark is skipped in every text format",
          "[io][mesh_reader]") {
  const std::string bom = "\xEF\xBB\xBF";
  for (const TextCase& c : text_cases("\n")) {
    SECTION(c.format) {
      check_tetrahedron(rsym::read_mesh(write_file("bom_" + c.file, bom + c.content)), c.format);
    }
  }
  SECTION("OBJ whose first line is a vertex, without an extension") {
    // The first vertex must not be lost to the mark, nor the format to the missing extension.
    const std::string path =
        write_file("bom_obj_without_extension", bom + "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n" +
                                                    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
    check_tetrahedron(rsym::read_mesh(path), "obj");
  }
  SECTION("OFF without an extension, and a file that is only the mark") {
    check_tetrahedron(rsym::read_mesh(write_file("bom_off", bom + to_off(tetrahedron()))), "off");
    check_error(write_file("only_bom.off", bom + "\n"), "empty file");
  }
  SECTION("a binary STL header starting with the mark's bytes stays binary") {
    std::string stl = to_stl_binary(tetrahedron());
    stl.replace(0, 3, bom);
    const auto result = rsym::read_mesh(write_file("bom_binary.stl", stl));
    CHECK(result.format == "stl-binary");
    check_geometry(result, kTetrahedron);
  }
}

TEST_CASE("mesh_reader: CR, CRLF and LF line ends read the same in every text format",
          "[io][mesh_reader]") {
  for (const std::string line_end : {"\r", "\r\n", "\n", "\r\r\n"}) {
    const std::string name = line_end == "\r"     ? "cr"
                             : line_end == "\n"   ? "lf"
                             : line_end == "\r\n" ? "crlf"
                                                  : "crcrlf";
    for (const TextCase& c : text_cases(line_end)) {
      SECTION(name + " " + c.format) {
        check_tetrahedron(rsym::read_mesh(write_file(name + "_" + c.file, c.content)), c.format);
      }
    }
  }
  SECTION("CR-only OFF with blank lines, comments and the counts on the keyword line") {
    const std::string path = write_file(
        "cr_layout.off", "OFF 4 4 0 # counts\r\r# comment\r0 0 0\r1 0 0\r0 1 0\r0 0 1\r\r" +
                             std::string("3 0 2 1\r3 0 1 3\r3 0 3 2\r3 1 2 3"));
    check_tetrahedron(rsym::read_mesh(path), "off");
  }
  SECTION("a CR-only OBJ without an extension") {
    const std::string path = write_file(
        "cr_obj_without_extension",
        "v 0 0 0\rv 1 0 0\rv 0 1 0\rv 0 0 1\rf 1 3 2\rf 1 2 4\rf 1 4 3\rf 2 3 4\r");
    check_tetrahedron(rsym::read_mesh(path), "obj");
  }
}

TEST_CASE("mesh_reader: coordinates up to 1e150 in magnitude are read", "[io][mesh_reader]") {
  const std::string path = write_file(
      "large.off", "OFF\n4 1 0\n0 0 0\n1e150 0 0\n0 -1e150 0\n0 0 9.99e149\n3 0 1 2\n");
  const auto result = rsym::read_mesh(path);
  REQUIRE(result.mesh.num_vertices() == 4);
  CHECK(result.mesh.vertices(1, 0) == 1e150);
  CHECK(result.mesh.vertices(2, 1) == -1e150);
  CHECK(result.mesh.vertices(3, 2) == 9.99e149);
}

TEST_CASE("mesh_reader: a binary STL with fewer than 50 bytes of padding is read",
          "[io][mesh_reader]") {
  for (const size_t padding : {1, 49}) {
    const std::string stl = to_stl_binary(quad_cube()) + std::string(padding, '\0');
    const auto result =
        rsym::read_mesh(write_file("padded_" + std::to_string(padding) + ".stl", stl));
    CHECK(result.format == "stl-binary");
    check_geometry(result, {8, 12, 6.0, 1.0});
  }
}
