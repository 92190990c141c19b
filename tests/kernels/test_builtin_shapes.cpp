#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "kernels/builtin_shapes.h"
#include "tests/support/shape_checks.h"

using namespace rsym::testing;  // the shared checks and kPi

TEST_CASE("builtin shapes have good quality and correct topology", "[builtin_shapes][shape_generators]") {
  const auto exp = builtin_expectations();
  const auto shapes = rsym::builtin_shapes();
  REQUIRE(shapes.size() == exp.size());
  for (const auto& info : shapes) {
    SECTION(info.name) {
      REQUIRE(exp.count(info.name) == 1);
      CHECK_FALSE(info.description.empty());
      const auto& e = exp.at(info.name);
      const rsym::TriangleMesh m = rsym::make_builtin_shape(info.name);
      check_quality(info.name, m, e, e.default_target);
    }
  }
}

TEST_CASE("generators honour other vertex targets", "[builtin_shapes][shape_generators]") {
  const auto exp = builtin_expectations();
  for (const std::string name : {"sphere", "torus", "cube", "plane", "cylinder", "ellipsoid-triaxial"}) {
    for (int target : {1500, 12000}) {
      const rsym::TriangleMesh m = rsym::make_builtin_shape(name, target);
      check_quality(name + " @" + std::to_string(target), m, exp.at(name), target);
    }
  }
}

TEST_CASE("open shapes face outward (+z for the patches, away from the axis for the tube)",
          "[builtin_shapes][shape_generators]") {
  for (const std::string name : {"plane", "wavy-sheet", "cylinder"}) {
    const rsym::TriangleMesh m = rsym::make_builtin_shape(name, 2000);
    int wrong = 0;
    for (int f = 0; f < m.num_faces(); ++f) {
      const Eigen::Vector3d a = m.vertices.row(m.faces(f, 0)), b = m.vertices.row(m.faces(f, 1)),
                            c = m.vertices.row(m.faces(f, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const Eigen::Vector3d centre = (a + b + c) / 3.0;
      const Eigen::Vector3d out =
          name == "cylinder" ? Eigen::Vector3d(centre.x(), centre.y(), 0) : Eigen::Vector3d(0, 0, 1);
      if (n.dot(out) <= 0) ++wrong;
    }
    INFO(name);
    CHECK(wrong == 0);
  }
}

TEST_CASE("unknown builtin name throws", "[builtin_shapes][shape_generators]") {
  CHECK_THROWS_AS(rsym::make_builtin_shape("dodecahedron"), std::invalid_argument);
  try {
    rsym::make_builtin_shape("dodecahedron");
  } catch (const std::invalid_argument& ex) {
    CHECK(std::string(ex.what()).find("arms-bent") != std::string::npos);
  }
}
