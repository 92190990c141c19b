// validate_and_orient: every topological defect the intake must reject gets a clear
// one-line message; repairable things (orientation, isolated vertices) are repaired.
#include <catch2/catch.hpp>

#include <set>

#include <Eigen/Geometry>

#include "kernels/errors.h"
#include "kernels/halfedge_mesh.h"
#include "kernels/mesh_validation.h"
#include "kernels/shape_generators.h"

using namespace rsym;

namespace {

TriangleMesh make_mesh(std::vector<Eigen::Vector3d> vertices, std::vector<Eigen::Vector3i> faces) {
  TriangleMesh mesh;
  mesh.vertices.resize(vertices.size(), 3);
  for (std::size_t i = 0; i < vertices.size(); ++i) mesh.vertices.row(i) = vertices[i];
  mesh.faces.resize(faces.size(), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) mesh.faces.row(i) = faces[i];
  return mesh;
}

TriangleMesh tetrahedron() {
  return make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                   {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
}

double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.vertices.row(m.faces(f, 0)), b = m.vertices.row(m.faces(f, 1)),
                          c = m.vertices.row(m.faces(f, 2));
    v += a.dot(b.cross(c)) / 6;
  }
  return v;
}

// Expects validation to fail with a single-line message containing `words`.
void require_rejected(const TriangleMesh& mesh, const std::string& words) {
  try {
    validate_and_orient(mesh);
    FAIL("accepted a mesh that should be rejected for: " << words);
  } catch (const InvalidInputException& e) {
    const std::string message = e.what();
    INFO(message);
    CHECK(message.find(words) != std::string::npos);
    CHECK(message.find('\n') == std::string::npos);
  }
}

}  // namespace

TEST_CASE("a valid closed mesh passes and is oriented outward", "[validation]") {
  const MeshValidationResult ok = validate_and_orient(tetrahedron());
  CHECK(ok.faces_flipped == 0);
  CHECK(ok.num_components == 1);
  CHECK(signed_volume(ok.mesh) > 0);

  TriangleMesh inward = tetrahedron();
  for (int f = 0; f < inward.num_faces(); ++f) std::swap(inward.faces(f, 1), inward.faces(f, 2));
  const MeshValidationResult turned = validate_and_orient(inward);
  CHECK(turned.faces_flipped == 4);
  CHECK(signed_volume(turned.mesh) > 0);
}

TEST_CASE("inconsistently oriented faces are flipped to agree", "[validation]") {
  TriangleMesh mesh = icosphere(1.0, 500);
  for (int f = 0; f < mesh.num_faces(); f += 3) std::swap(mesh.faces(f, 1), mesh.faces(f, 2));
  const MeshValidationResult result = validate_and_orient(mesh);
  CHECK(result.faces_flipped == (mesh.num_faces() + 2) / 3);
  CHECK(signed_volume(result.mesh) > 0);
  CHECK_NOTHROW(HalfedgeMesh(result.mesh));
}

TEST_CASE("isolated vertices are dropped and the input ids kept", "[validation]") {
  TriangleMesh mesh = make_mesh({{5, 5, 5}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {9, 9, 9}, {0, 0, 1}},
                                {{1, 3, 2}, {1, 2, 5}, {1, 5, 3}, {2, 3, 5}});
  const MeshValidationResult result = validate_and_orient(mesh);
  CHECK(result.isolated_vertices_dropped == 2);
  CHECK(result.mesh.num_vertices() == 4);
  CHECK(result.original_vertex == std::vector<int>{1, 2, 3, 5});
}

TEST_CASE("several connected components are accepted", "[validation]") {
  TriangleMesh a = tetrahedron(), both;
  both.vertices.resize(8, 3);
  both.vertices << a.vertices, (a.vertices.rowwise() + Eigen::RowVector3d(5, 0, 0));
  both.faces.resize(8, 3);
  both.faces << a.faces, (a.faces.array() + 4).matrix();
  const MeshValidationResult result = validate_and_orient(both);
  CHECK(result.num_components == 2);
  CHECK(HalfedgeMesh(result.mesh).num_components() == 2);
}

TEST_CASE("defective meshes are rejected with a one-line reason", "[validation]") {
  SECTION("no faces") { require_rejected(make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}), "no faces"); }
  SECTION("NaN coordinate") {
    require_rejected(make_mesh({{0, 0, 0}, {NAN, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}), "vertex 1 has a non-finite");
  }
  SECTION("Inf coordinate") {
    require_rejected(make_mesh({{0, 0, 0}, {1, 0, 0}, {0, INFINITY, 0}}, {{0, 1, 2}}), "non-finite");
  }
  SECTION("index out of range") {
    require_rejected(make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 7}}), "refers to vertex 7");
  }
  SECTION("repeated corner") {
    require_rejected(make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 1}}), "repeated corner");
  }
  SECTION("zero-area face") {
    TriangleMesh mesh = tetrahedron();
    mesh.vertices.conservativeResize(5, 3);
    mesh.vertices.row(4) = Eigen::RowVector3d(0.5, 0.5, 0);  // on the edge (1, 2)
    mesh.faces.conservativeResize(5, 3);
    mesh.faces.row(4) << 1, 2, 4;
    require_rejected(mesh, "zero area");
  }
  SECTION("zero total area") {
    require_rejected(make_mesh({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}}), "zero total area");
  }
  SECTION("edge shared by three faces") {
    require_rejected(make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
                               {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}),
                     "non-manifold edge");
  }
  SECTION("two fans touching at a vertex are split, not rejected") {
    // Two triangles around vertex 0 that share nothing else (a bow tie), as in SCAPE's meshes.
    const MeshValidationResult r = validate_and_orient(
        make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}}));
    CHECK(r.non_manifold_vertices_split == 1);
    REQUIRE(r.mesh.num_vertices() == 6);
    CHECK(r.original_vertex[5] == 0);  // the copy maps back to the input vertex
    CHECK(r.mesh.vertices.row(5) == r.mesh.vertices.row(0));
    // After the split each face has its own copy of the tip: no vertex is shared between the faces.
    std::set<int> first(r.mesh.faces.row(0).data(), r.mesh.faces.row(0).data() + 3);
    for (int c = 0; c < 3; ++c) CHECK(first.count(r.mesh.faces(1, c)) == 0);
    CHECK(r.num_components == 2);
  }
  SECTION("Moebius strip") {
    // A strip of 5 quads whose ends are glued with a half twist.
    const int n = 10;
    std::vector<Eigen::Vector3d> v;
    for (int i = 0; i < n; ++i) {
      const double t = 2 * M_PI * i / n, w = 0.3;
      for (int side : {-1, 1}) {
        const double s = side * w;
        v.push_back({(1 + s * std::cos(t / 2)) * std::cos(t), (1 + s * std::cos(t / 2)) * std::sin(t),
                     s * std::sin(t / 2)});
      }
    }
    std::vector<Eigen::Vector3i> f;
    for (int i = 0; i < n; ++i) {
      const int a = 2 * i, b = 2 * i + 1;
      int c = 2 * ((i + 1) % n), d = c + 1;
      if (i == n - 1) std::swap(c, d);  // the half twist
      f.push_back({a, c, b});
      f.push_back({b, c, d});
    }
    require_rejected(make_mesh(v, f), "not orientable");
  }
}
