#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "kernels/arms_body.h"
#include "kernels/builtin_shapes.h"
#include "tests/support/shape_checks.h"

using namespace rsym::testing;  // the shared checks and kPi

TEST_CASE("arms_body is deterministic; its seed only changes the meshing", "[arms_body][shape_generators]") {
  const auto m1 = rsym::arms_body(3, 5, 2500);
  const auto m2 = rsym::arms_body(3, 5, 2500);
  CHECK(m1.mesh.vertices == m2.mesh.vertices);
  CHECK(m1.mesh.faces == m2.mesh.faces);
  CHECK(m1.tip_vertices == m2.tip_vertices);
  check_quality("arms k=3 @2500", m1.mesh, builtin_expectations().at("arms"), 2500);
  const auto m3 = rsym::arms_body(3, 6, 2500);  // the seed only changes the meshing
  const bool same = m3.mesh.vertices.rows() == m1.mesh.vertices.rows() && m3.mesh.vertices == m1.mesh.vertices;
  CHECK_FALSE(same);
  CHECK(std::abs(stats(m3.mesh).area / stats(m1.mesh).area - 1) < 0.005);
}

TEST_CASE("arm tips are intrinsically congruent, straight and bent", "[arms_body][shape_generators]") {
  const int k = 5;
  const auto straight = rsym::arms_body(k, 1, 6000);
  const auto bent = rsym::arms_body(k, 1, 6000, rsym::builtin_arm_bend_angles());
  REQUIRE(straight.tip_vertices.size() == static_cast<size_t>(k));
  REQUIRE(bent.tip_vertices.size() == static_cast<size_t>(k));
  const double sigma = 0.2;  // weight negligible beyond 0.8 < rigid tip length
  REQUIRE(bent.arm_tip_rigid_length > 4 * sigma);
  std::vector<double> areas;
  for (const auto* body : {&straight, &bent})
    for (int i = 0; i < k; ++i) {
      const int v = body->tip_vertices[i];
      const Eigen::Vector3d tip = body->tip_points[i];
      CHECK((body->mesh.vertices.row(v).transpose() - tip).norm() < 1e-12);
      areas.push_back(weighted_area(body->mesh, tip, sigma));
    }
  const double amin = *std::min_element(areas.begin(), areas.end());
  const double amax = *std::max_element(areas.begin(), areas.end());
  INFO("tip weighted areas " << amin << " .. " << amax);
  CHECK(amax / amin - 1 < 0.005);
  // straight tips: the rotated tip of arm 0 is the tip of arm i
  for (int i = 1; i < k; ++i) {
    const double ang = 2 * kPi * i / k;
    const Eigen::Vector3d t0 = straight.tip_points[0];
    const Eigen::Vector3d rot(std::cos(ang) * t0.x() - std::sin(ang) * t0.y(),
                              std::sin(ang) * t0.x() + std::cos(ang) * t0.y(), t0.z());
    CHECK((rot - straight.tip_points[i]).norm() < 1e-12);
  }
  const double a_straight = stats(straight.mesh).area, a_bent = stats(bent.mesh).area;
  INFO("areas straight " << a_straight << " bent " << a_bent);
  CHECK(std::abs(a_bent / a_straight - 1) < 0.01);
}

TEST_CASE("tripod tips: identical arms are congruent, distinct arms are not", "[arms_body][shape_generators]") {
  const double sigma = 0.15;  // weight negligible beyond 0.6, short of the hub (arms 1.1 to 1.3 long)
  std::vector<double> areas[2];
  int kind = 0;
  for (const rsym::TripodArms arms : {rsym::TripodArms::identical, rsym::TripodArms::distinct}) {
    const rsym::ArmsBody body = rsym::tripod(arms);
    REQUIRE(body.tip_vertices.size() == 3);
    if (arms == rsym::TripodArms::identical)
      CHECK(body.arm_tip_rigid_length > 4 * sigma);  // the weights below see copies only
    else
      CHECK(body.arm_tip_rigid_length == 0);
    for (int i = 0; i < 3; ++i) {
      CHECK((body.mesh.vertices.row(body.tip_vertices[i]).transpose() - body.tip_points[i]).norm() < 1e-12);
      areas[kind].push_back(weighted_area(body.mesh, body.tip_points[i], sigma));
    }
    ++kind;
  }
  const auto [imin, imax] = std::minmax_element(areas[0].begin(), areas[0].end());
  INFO("identical tips' weighted areas " << *imin << " .. " << *imax);
  CHECK(*imax / *imin - 1 < 0.01);
  // Distinct: a thicker arm carries more area near its tip (thickness ratios 1.67 and 1.7).
  const std::vector<double>& d = areas[1];
  INFO("distinct tips' weighted areas " << d[0] << ", " << d[1] << ", " << d[2]);
  CHECK(d[1] > 1.2 * d[0]);
  CHECK(d[2] > 1.2 * d[1]);
}

TEST_CASE("arms_body rejects impossible designs", "[arms_body][shape_generators]") {
  rsym::ArmsBodyDesign design;
  design.arms.resize(2);
  design.arms[1].elevation = 1.0;  // > pi/4
  CHECK_THROWS_AS(rsym::arms_body(design, 1, 2000), std::invalid_argument);
  design.arms[1].elevation = 0;
  design.arms[0].half_height = 0;
  CHECK_THROWS_AS(rsym::arms_body(design, 1, 2000), std::invalid_argument);
  design.arms[0].half_height = 0.22;
  design.body_half_height_below = -1;
  CHECK_THROWS_AS(rsym::arms_body(design, 1, 2000), std::invalid_argument);
  design.arms.clear();
  design.body_half_height_below = 0.6;
  CHECK_THROWS_AS(rsym::arms_body(design, 1, 2000), std::invalid_argument);
}
