// Tests of read_mesh() on files it must refuse: one test per problem, each checking the
// "<path>: <problem>" one-line message.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <future>
#include <string>

#include "io/mesh_reader.h"
#include "test_mesh_reader_support.h"

using namespace mesh_reader_test;
namespace fs = std::filesystem;

TEST_CASE("mesh_reader error: missing file", "[io][mesh_reader][errors]") {
  check_error((scratch_directory() / "does_not_exist.off").string(), "no such file");
}

TEST_CASE("mesh_reader error: a directory", "[io][mesh_reader][errors]") {
  const fs::path directory = scratch_directory() / "a_directory.off";
  fs::create_directories(directory);
  check_error(directory.string(), "is a directory");
}

TEST_CASE("mesh_reader error: unreadable file", "[io][mesh_reader][errors]") {
  const std::string path = write_file("no_permission.off", to_off(tetrahedron()));
  fs::permissions(path, fs::perms::none);
  if (std::FILE* file = std::fopen(path.c_str(), "rb")) {
    // root (as in many containers) reads any file: there is nothing to test.
    std::fclose(file);
    WARN("skipped: this user can read a file with no permissions");
    return;
  }
  check_error(path, "permission denied");
}

TEST_CASE("mesh_reader error: empty file", "[io][mesh_reader][errors]") {
  check_error(write_file("empty.off", ""), "empty file");
  check_error(write_file("blank.obj", "  \n\n \t\n"), "empty file");
}

TEST_CASE("mesh_reader error: garbage bytes and unknown formats", "[io][mesh_reader][errors]") {
  std::string garbage;
  std::uint32_t state = 12345;
  for (int i = 0; i < 1000; ++i) {
    state = state * 1664525u + 1013904223u;
    garbage += static_cast<char>(state >> 24);
  }
  garbage[10] = '\0';  // certainly binary
  check_error(write_file("garbage.dat", garbage), "unknown format");
  check_error(write_file("garbage.off", garbage), "unknown format");
  check_error(write_file("notes.txt", "hello, this is not a mesh\n"), "unknown format");
  // An extension that promises a format the content does not have.
  check_error(write_file("text.ply", "hello\n"), "not a PLY file");
  check_error(write_file("words.off", "OFF\nfour 4 0\n"), "'four' is not a number");
}

TEST_CASE("mesh_reader error: truncated files", "[io][mesh_reader][errors]") {
  const Shape cube = quad_cube();
  SECTION("OFF with fewer vertices than its header") {
    check_error(write_file("short_vertices.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n"),
                "truncated: the header says 4 vertices but the file ends after 2");
  }
  SECTION("OFF with fewer faces than its header") {
    check_error(write_file("short_faces.off", "OFF\n4 4 0\n" + kTetrahedronVertices + "3 0 1 2\n"),
                "truncated: the header says 4 faces but the file ends after 1");
  }
  SECTION("ASCII PLY") {
    std::string text = to_ply_ascii(cube);
    text.resize(text.size() - 20);
    check_error(write_file("short.ply", text), "truncated");
  }
  SECTION("binary PLY cut short, little and big endian") {
    std::string le = to_ply_binary(cube, false);
    le.resize(le.size() - 3);
    check_error(write_file("short_le.ply", le), "truncated: the data ends in face 5");
    std::string be = to_ply_binary(cube, true);
    be.resize(be.size() - 200);
    check_error(write_file("short_be.ply", be), "truncated: the data ends in vertex");
  }
  SECTION("PLY header without end_header") {
    check_error(write_file("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"),
                "truncated: the PLY header has no 'end_header' line");
  }
  SECTION("binary STL cut short") {
    std::string stl = to_stl_binary(cube);
    stl.resize(stl.size() - 10);
    check_error(write_file("short_binary.stl", stl),
                "truncated: the binary STL header says 12 triangles");
    check_error(write_file("tiny.stl", std::string(40, '\x01')), "truncated");
  }
  SECTION("ASCII STL cut inside a facet and before endsolid") {
    const std::string text = to_stl_ascii(cube);
    check_error(write_file("short_ascii.stl", text.substr(0, text.rfind("    endloop"))),
                "truncated: the file ends inside facet 11");
    check_error(write_file("no_endsolid.stl", text.substr(0, text.find("endsolid"))),
                "truncated: the file ends without 'endsolid'");
  }
}

TEST_CASE("mesh_reader error: non-numeric tokens", "[io][mesh_reader][errors]") {
  const std::string off =
      write_file("word.off", "OFF\n4 1 0\n0 0 0\n1 zero 0\n0 1 0\n0 0 1\n3 0 1 2\n");
  check_error(off, "line 4: vertex 1: coordinate 'zero' is not a number");
  check_error(write_file("half_number.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1.5x 0\n0 0 1\n3 0 1 2\n"),
              "coordinate '1.5x' is not a number");
  check_error(write_file("word_index.off", "OFF\n4 1 0\n" + kTetrahedronVertices + "3 0 one 2\n"),
              "face 0: vertex index 'one' is not a number");
  check_error(write_file("word.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"),
              "line 4: face 1: vertex index 'x' is not a number");
  check_error(write_file("word.ply",
                         "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                         "property float y\nproperty float z\nend_header\n0 abc 0\n"),
              "line 8: vertex 0: value 'abc' is not a number");
}

TEST_CASE("mesh_reader error: NaN and infinite coordinates name the vertex",
          "[io][mesh_reader][errors]") {
  check_error(write_file("nan.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 nan 0\n0 0 1\n3 0 1 2\n"),
              "line 5: vertex 2 has a NaN coordinate");
  check_error(write_file("inf.off", "OFF\n4 1 0\n0 0 0\n1 0 -inf\n0 1 0\n0 0 1\n3 0 1 2\n"),
              "vertex 1 has an infinite coordinate");
  check_error(write_file("overflow.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1e999\n3 0 1 2\n"),
              "vertex 3 has an infinite coordinate");
  check_error(write_file("nan.obj", "v 0 0 0\nv NaN 0 0\nv 0 1 0\nf 1 2 3\n"),
              "line 2: vertex 2 has a NaN coordinate");

  Shape shape = tetrahedron();
  shape.vertices[3][1] = std::nan("");
  check_error(write_file("nan_le.ply", to_ply_binary(shape, false)),
              "vertex 3 has a NaN coordinate");
  check_error(write_file("nan_binary.stl", to_stl_binary(shape)),
              "facet 1, vertex 2 has a NaN coordinate");
  shape.vertices[3][1] = INFINITY;
  check_error(write_file("inf_ascii.stl", to_stl_ascii(shape)),
              "facet 1, vertex 2 has an infinite coordinate");
}

TEST_CASE("mesh_reader error: face indices out of range or negative", "[io][mesh_reader][errors]") {
  check_error(write_file("range.off", "OFF\n4 2 0\n" + kTetrahedronVertices + "3 0 1 2\n3 0 1 4\n"),
              "line 8: face 1 refers to vertex 4 but the file has 4 vertices");
  check_error(write_file("negative.off", "OFF\n4 1 0\n" + kTetrahedronVertices + "3 0 -1 2\n"),
              "line 7: face 0 has negative vertex index -1");
  check_error(write_file("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 5\n"),
              "line 5: face 2 refers to vertex 5 but the file has 3 vertices");
  check_error(write_file("relative_too_far.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n"),
              "face 1 has relative vertex index -4 but only 3 vertices precede it");
  check_error(write_file("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "vertex index 0");

  Shape shape = tetrahedron();
  shape.faces[2][1] = 7;
  check_error(write_file("range_be.ply", to_ply_binary(shape, true)),
              "face 2 refers to vertex 7 but the file has 4 vertices");
  check_error(write_file("range.ply", to_ply_ascii(shape)), "face 2 refers to vertex 7");
  shape.faces[2][1] = -2;
  check_error(write_file("negative_le.ply", to_ply_binary(shape, false)),
              "face 2 has negative vertex index -2");
}

TEST_CASE("mesh_reader error: faces with fewer than 3 corners", "[io][mesh_reader][errors]") {
  check_error(write_file("two.off", "OFF\n4 2 0\n" + kTetrahedronVertices + "3 0 1 2\n2 0 1\n"),
              "line 8: face 1 has 2 corners; a face needs at least 3");
  check_error(write_file("missing_corner.off", "OFF\n4 1 0\n" + kTetrahedronVertices + "4 0 1 2\n"),
              "face 0 declares 4 corners but lists only 3");
  check_error(write_file("two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"),
              "line 4: face 1 has 2 corners; a face needs at least 3");
  Shape shape = tetrahedron();
  shape.faces[1] = {0, 1};
  check_error(write_file("two_le.ply", to_ply_binary(shape, false)), "face 1 has 2 corners");
  check_error(write_file("two.ply", to_ply_ascii(shape)), "face 1 has 2 corners");
  const std::string stl =
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
      "endloop\nendfacet\nendsolid s\n";
  check_error(write_file("two.stl", stl), "facet 0 has 2 corners");
}

TEST_CASE("mesh_reader error: vertices but no faces", "[io][mesh_reader][errors]") {
  check_error(write_file("points.off", "OFF\n4 0 0\n" + kTetrahedronVertices),
              "the file has 4 vertices but no faces");
  check_error(write_file("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n"),
              "the file has 3 vertices but no faces");
  check_error(write_file("points.ply",
                         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                         "property float y\nproperty float z\nend_header\n"
                         "0 0 0\n1 0 0\n0 1 0\n"),
              "the file has 3 vertices but no faces");
  check_error(write_file("nothing.off", "OFF\n0 0 0\n"), "no vertices");
  check_error(write_file("empty_solid.stl", "solid s\nendsolid s\n"), "no vertices");
}

TEST_CASE("mesh_reader error: coordinates beyond 1e150 in magnitude name the vertex",
          "[io][mesh_reader][errors]") {
  const std::string beyond = ", beyond what rsym can compute with (|x| <= 1e150)";
  check_error(write_file("huge.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1e300\n3 0 1 2\n"),
              "line 6: vertex 3 has a coordinate of magnitude 1e+300" + beyond);
  check_error(write_file("huge.obj", "v 0 0 0\nv -2.5e151 0 0\nv 0 1 0\nf 1 2 3\n"),
              "line 2: vertex 2 has a coordinate of magnitude 2.5e+151" + beyond);
  check_error(write_file("huge_ascii.ply",
                         "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                         "property float y\nproperty float z\nend_header\n0 1.01e150 0\n"),
              "vertex 0 has a coordinate of magnitude 1.01e+150" + beyond);
  Shape shape = tetrahedron();
  shape.vertices[3][2] = -1e200;  // z is a double in the binary PLY
  check_error(write_file("huge_be.ply", to_ply_binary(shape, true)),
              "vertex 3 has a coordinate of magnitude 1e+200" + beyond);
  check_error(write_file("huge_ascii.stl", to_stl_ascii(shape)),
              "facet 1, vertex 2 has a coordinate of magnitude 1e+200" + beyond);
}

TEST_CASE("mesh_reader error: CR-only line ends give the file's line numbers",
          "[io][mesh_reader][errors]") {
  check_error(write_file("cr_word.off", "OFF\r4 1 0\r0 0 0\r1 zero 0\r0 1 0\r0 0 1\r3 0 1 2\r"),
              "line 4: vertex 1: coordinate 'zero' is not a number");
  check_error(write_file("cr_blank_lines.obj", "v 0 0 0\r\rv 1 0 0\rv 0 1 0\rf 1 2 x\r"),
              "line 5: face 1: vertex index 'x' is not a number");
  check_error(write_file("cr_short.off", "OFF\r4 4 0\r0 0 0\r1 0 0\r"),
              "truncated: the header says 4 vertices but the file ends after 2");
}

TEST_CASE("mesh_reader error: a binary STL whose size disagrees with its triangle count",
          "[io][mesh_reader][errors]") {
  // 12 triangles (684 bytes) under a header that counts 6.
  std::string stl = to_stl_binary(quad_cube());
  stl[80] = 6;
  check_error(write_file("half_count.stl", stl),
              "the binary STL header says 6 triangles but the file's 684 bytes hold 12 "
              "(84-byte header, 50 bytes per triangle)");
  stl[80] = 0;
  check_error(write_file("zero_count.stl", stl), "header says 0 triangles but the file's 684");
  // One whole record more than the count is no longer padding.
  check_error(write_file("extra_record.stl", to_stl_binary(quad_cube()) + std::string(50, '\0')),
              "the binary STL header says 12 triangles but the file's 734 bytes hold 13");
}

namespace {

// Creates the FIFO `name` in the scratch directory and returns its path.
std::string make_fifo(const std::string& name) {
  const std::string path = (scratch_directory() / name).string();
  REQUIRE(mkfifo(path.c_str(), 0600) == 0);
  return path;
}

}  // namespace

TEST_CASE("mesh_reader error: a FIFO is refused without being opened",
          "[io][mesh_reader][errors]") {
  const std::string path = make_fifo("pipe.off");
  // Opening a FIFO blocks until a writer appears, so read_mesh runs on another thread; should
  // it block, the test opens the write end itself (which releases the reader) and fails.
  auto message = std::async(std::launch::async, [&path] { return error_of(path); });
  if (message.wait_for(std::chrono::seconds(10)) == std::future_status::timeout) {
    const int writer = open(path.c_str(), O_WRONLY | O_NONBLOCK);
    if (writer >= 0) close(writer);
    FAIL("read_mesh opened the FIFO and blocked");
  }
  const std::string text = message.get();
  INFO("message: " << text);
  CHECK(text == path + ": not a regular file (a FIFO)");
}

TEST_CASE("mesh_reader error: a character device is refused", "[io][mesh_reader][errors]") {
  // /dev/null rather than /dev/zero: should the check fail, reading it ends at once.
  if (!fs::exists("/dev/null")) {
    WARN("skipped: no /dev/null");
    return;
  }
  check_error("/dev/null", "not a regular file (a character device)");
}

TEST_CASE("mesh_reader error: a file larger than 2 GiB is refused before it is read",
          "[io][mesh_reader][errors]") {
  // Sparse: ftruncate allocates no blocks, so the file costs no disk space.
  const std::string path = (scratch_directory() / "huge_sparse.stl").string();
  const int file = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  REQUIRE(file >= 0);
  const off_t size = (off_t{1} << 31) + 1;  // kMaxMeshFileBytes of mesh_reader.cpp, plus 1
  const bool made = ftruncate(file, size) == 0;
  close(file);
  if (!made) {
    WARN("skipped: this file system cannot make a sparse file of 2 GiB");
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  check_error(path,
              "the file has 2147483649 bytes, more than the limit of 2147483648 bytes (2 GiB)");
  // Refused from its size alone: reading 2 GiB of zeros would take far longer.
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(1));
  fs::remove(path);
}

TEST_CASE("mesh_reader error: PLY element counts beyond the body are refused, empty elements skipped",
          "[io][mesh_reader][errors]") {
  const std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                             "property float y\nproperty float z\n";
  const std::string faces = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string body;
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  body.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  body.push_back(3);
  for (int v : {0, 1, 2}) body.append(reinterpret_cast<const char*>(&v), 4);
  // An element with a property needs a byte per item: 10^13 items cannot fit in 49 bytes.
  check_error(write_file("huge_count.ply", header + "element normal 10000000000000\nproperty uchar n\n" + faces + body),
              "element 'normal' declares 10000000000000 items, but the body has only 49 bytes");
  // Without properties it occupies nothing, and the reader does not count through its items
  // (the fuzzer's input: 10^13 empty items read for minutes).
  const auto start = std::chrono::steady_clock::now();
  const rsym::MeshReadResult read =
      rsym::read_mesh(write_file("empty_element.ply", header + "element marker 10000000000000\n" + faces + body));
  CHECK(read.mesh.num_vertices() == 3);
  CHECK(read.mesh.num_faces() == 1);
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(5));
}
