#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "kernels/shape_generators.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

struct MeshStats {
  int V = 0, E = 0, F = 0;
  int boundary_edges = 0;
  bool manifold_edges = true;        // every undirected edge in 1 or 2 faces
  bool consistent_orientation = true;  // every directed edge at most once
  int euler = 0;
  double min_area = 0, area = 0, signed_volume = 0;
  double min_angle_deg = 180, frac_under_25 = 0;
  double edge_ratio = 0, mean_edge = 0;
  bool unused_vertices = false;
  bool duplicate_vertices = false;
};

MeshStats stats(const rsym::TriangleMesh& m) {
  MeshStats s;
  s.V = m.num_vertices();
  s.F = m.num_faces();
  std::map<std::pair<int, int>, int> undirected;
  std::set<std::pair<int, int>> directed;
  std::vector<char> used(s.V, 0);
  double emin = 1e300, emax = 0, esum = 0;
  int under25 = 0;
  s.min_area = 1e300;
  for (int f = 0; f < s.F; ++f) {
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) {
      const int a = m.faces(f, k), b = m.faces(f, (k + 1) % 3);
      used[a] = 1;
      if (!directed.insert({a, b}).second) s.consistent_orientation = false;
      undirected[{std::min(a, b), std::max(a, b)}]++;
      p[k] = m.vertices.row(a).transpose();
    }
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double area = 0.5 * n.norm();
    s.area += area;
    s.min_area = std::min(s.min_area, area);
    s.signed_volume += p[0].dot(p[1].cross(p[2])) / 6.0;
    double fmin = 180;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
      const double ang = std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / kPi;
      fmin = std::min(fmin, ang);
    }
    s.min_angle_deg = std::min(s.min_angle_deg, fmin);
    if (fmin < 25.0) ++under25;
  }
  for (const auto& e : undirected) {
    if (e.second > 2) s.manifold_edges = false;
    if (e.second == 1) ++s.boundary_edges;
    const double len = (m.vertices.row(e.first.first) - m.vertices.row(e.first.second)).norm();
    emin = std::min(emin, len);
    emax = std::max(emax, len);
    esum += len;
  }
  s.E = static_cast<int>(undirected.size());
  s.euler = s.V - s.E + s.F;
  s.frac_under_25 = static_cast<double>(under25) / std::max(1, s.F);
  s.edge_ratio = emax / emin;
  s.mean_edge = esum / std::max(1, s.E);
  s.unused_vertices = std::count(used.begin(), used.end(), 0) > 0;
  // duplicates: sort positions
  std::vector<std::array<double, 3>> pos(s.V);
  for (int v = 0; v < s.V; ++v) pos[v] = {m.vertices(v, 0), m.vertices(v, 1), m.vertices(v, 2)};
  std::sort(pos.begin(), pos.end());
  for (int v = 1; v < s.V; ++v) {
    const double d = std::sqrt(std::pow(pos[v][0] - pos[v - 1][0], 2) + std::pow(pos[v][1] - pos[v - 1][1], 2) +
                               std::pow(pos[v][2] - pos[v - 1][2], 2));
    if (d < 1e-9 * s.mean_edge) s.duplicate_vertices = true;
  }
  return s;
}

double ellipsoid_area(double a, double b, double c) {
  const int nt = 1000, np = 2000;
  double A = 0;
  for (int i = 0; i < nt; ++i) {
    const double t = (i + 0.5) * kPi / nt;
    for (int j = 0; j < np; ++j) {
      const double p = (j + 0.5) * 2 * kPi / np;
      const Eigen::Vector3d rt(a * std::cos(t) * std::cos(p), b * std::cos(t) * std::sin(p), -c * std::sin(t));
      const Eigen::Vector3d rp(-a * std::sin(t) * std::sin(p), b * std::sin(t) * std::cos(p), 0);
      A += rt.cross(rp).norm();
    }
  }
  return A * (kPi / nt) * (2 * kPi / np);
}

struct Expect {
  bool closed;
  int euler;
  double area;  // <= 0: no analytic value
  int default_target;
};

std::map<std::string, Expect> expectations() {
  return {
      {"sphere", {true, 2, 4 * kPi, 5000}},
      {"plane", {false, 1, 2.0, 5000}},
      {"cylinder", {false, 0, 2 * kPi * 0.5 * 2.0, 5000}},
      {"torus", {true, 0, 4 * kPi * kPi * 1.0 * 0.35, 6000}},
      {"ellipsoid-revolution", {true, 2, ellipsoid_area(1.0, 1.0, 0.6), 5000}},
      {"ellipsoid-triaxial", {true, 2, ellipsoid_area(1.2, 0.9, 0.6), 5000}},
      {"cube", {true, 2, 6.0, 5000}},
      {"wavy-sheet", {false, 1, 1.0 * rsym::wavy_sheet_arclength(2.0, 0.1, 1.0), 5000}},
      {"bumpy-sphere", {true, 2, -1, 12000}},
      {"arms", {true, 2, -1, 6000}},
      {"arms-bent", {true, 2, -1, 6000}},
      {"tripod", {true, 2, -1, 6000}},
      {"tripod-distinct", {true, 2, -1, 6000}},
  };
}

void check_quality(const std::string& name, const rsym::TriangleMesh& m, const Expect& e,
                   int target) {
  const MeshStats s = stats(m);
  INFO(name << ": V=" << s.V << " F=" << s.F << " min angle=" << s.min_angle_deg
            << " under25=" << s.frac_under_25 << " edge ratio=" << s.edge_ratio
            << " area=" << s.area << " (expected " << e.area << ") euler=" << s.euler
            << " boundary edges=" << s.boundary_edges);
  WARN(name << ": V=" << s.V << " min angle=" << s.min_angle_deg << " under25=" << s.frac_under_25
            << " edge ratio=" << s.edge_ratio << " area err="
            << (e.area > 0 ? s.area / e.area - 1 : 0.0));
  CHECK(s.manifold_edges);
  CHECK(s.consistent_orientation);
  CHECK_FALSE(s.unused_vertices);
  CHECK_FALSE(s.duplicate_vertices);
  if (e.closed) {
    CHECK(s.boundary_edges == 0);
    CHECK(s.signed_volume > 0);
  } else {
    CHECK(s.boundary_edges > 0);
  }
  CHECK(s.euler == e.euler);
  CHECK(s.min_area > 1e-6 * s.mean_edge * s.mean_edge);
  CHECK(s.min_angle_deg > 15.0);
  CHECK(s.frac_under_25 < 0.05);
  CHECK(s.edge_ratio < 3.0);
  CHECK(std::abs(s.V - target) < 0.3 * target);
  if (e.area > 0) CHECK(std::abs(s.area / e.area - 1.0) < 0.01);
}

// Area of faces near p, with a smooth Gaussian weight (insensitive to the mesh's details).
double weighted_area(const rsym::TriangleMesh& m, const Eigen::Vector3d& p, double sigma) {
  double A = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.vertices.row(m.faces(f, 0)), b = m.vertices.row(m.faces(f, 1)),
                          c = m.vertices.row(m.faces(f, 2));
    const double d2 = ((a + b + c) / 3.0 - p).squaredNorm();
    A += 0.5 * (b - a).cross(c - a).norm() * std::exp(-d2 / (2 * sigma * sigma));
  }
  return A;
}

}  // namespace

TEST_CASE("builtin shapes have good quality and correct topology", "[shape_generators]") {
  const auto exp = expectations();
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

TEST_CASE("generators honour other vertex targets", "[shape_generators]") {
  const auto exp = expectations();
  for (const std::string name : {"sphere", "torus", "cube", "plane", "cylinder", "ellipsoid-triaxial"}) {
    for (int target : {1500, 12000}) {
      const rsym::TriangleMesh m = rsym::make_builtin_shape(name, target);
      check_quality(name + " @" + std::to_string(target), m, exp.at(name), target);
    }
  }
}

TEST_CASE("open shapes face outward (+z for the patches, away from the axis for the tube)",
          "[shape_generators]") {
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

TEST_CASE("unknown builtin name throws", "[shape_generators]") {
  CHECK_THROWS_AS(rsym::make_builtin_shape("dodecahedron"), std::invalid_argument);
  try {
    rsym::make_builtin_shape("dodecahedron");
  } catch (const std::invalid_argument& ex) {
    CHECK(std::string(ex.what()).find("arms-bent") != std::string::npos);
  }
}

TEST_CASE("generators are deterministic", "[shape_generators]") {
  const auto a = rsym::bumpy_sphere(1.0, 12, 0.15, 7, 3000);
  const auto b = rsym::bumpy_sphere(1.0, 12, 0.15, 7, 3000);
  const auto c = rsym::bumpy_sphere(1.0, 12, 0.15, 8, 3000);
  CHECK(a.vertices == b.vertices);
  CHECK(a.faces == b.faces);
  CHECK_FALSE(a.vertices == c.vertices);
  const auto e1 = rsym::ellipsoid(1.2, 0.9, 0.6, 2000);
  const auto e2 = rsym::ellipsoid(1.2, 0.9, 0.6, 2000);
  CHECK(e1.vertices == e2.vertices);
  const auto m1 = rsym::arms_body(3, 5, 2500);
  const auto m2 = rsym::arms_body(3, 5, 2500);
  CHECK(m1.mesh.vertices == m2.mesh.vertices);
  CHECK(m1.mesh.faces == m2.mesh.faces);
  CHECK(m1.tip_vertices == m2.tip_vertices);
  check_quality("arms k=3 @2500", m1.mesh, expectations().at("arms"), 2500);
  const auto m3 = rsym::arms_body(3, 6, 2500);  // the seed only changes the meshing
  const bool same = m3.mesh.vertices.rows() == m1.mesh.vertices.rows() && m3.mesh.vertices == m1.mesh.vertices;
  CHECK_FALSE(same);
  CHECK(std::abs(stats(m3.mesh).area / stats(m1.mesh).area - 1) < 0.005);
}

TEST_CASE("sphere and ellipsoid vertices lie on their surfaces", "[shape_generators]") {
  const auto s = rsym::icosphere(2.0, 3000);
  for (int v = 0; v < s.num_vertices(); ++v) CHECK(std::abs(s.vertices.row(v).norm() - 2.0) < 1e-12);
  const auto e = rsym::ellipsoid(1.2, 0.9, 0.6, 3000);
  double worst = 0;
  for (int v = 0; v < e.num_vertices(); ++v) {
    const double f = std::pow(e.vertices(v, 0) / 1.2, 2) + std::pow(e.vertices(v, 1) / 0.9, 2) +
                     std::pow(e.vertices(v, 2) / 0.6, 2) - 1;
    worst = std::max(worst, std::abs(f));
  }
  CHECK(worst < 1e-10);
}

TEST_CASE("wavy sheet is isometric to its flat domain", "[shape_generators]") {
  const auto w = rsym::wavy_sheet(2.0, 1.0, 0.1, 1.0, 5000);
  const auto f = rsym::wavy_sheet_flat_domain(2.0, 1.0, 0.1, 1.0, 5000);
  REQUIRE(w.faces == f.faces);
  REQUIRE(w.num_vertices() == f.num_vertices());
  const MeshStats sw = stats(w), sf = stats(f);
  CHECK(std::abs(sw.area / sf.area - 1) < 1e-3);
  CHECK(std::abs(sf.area - rsym::wavy_sheet_arclength(2.0, 0.1, 1.0)) < 1e-9);
  CHECK(sf.min_angle_deg > 25.0);
  for (int v = 0; v < f.num_vertices(); ++v) CHECK(f.vertices(v, 2) == 0.0);
  double worst = 0;
  for (int t = 0; t < w.num_faces(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = w.faces(t, k), b = w.faces(t, (k + 1) % 3);
      const double lw = (w.vertices.row(a) - w.vertices.row(b)).norm();
      const double lf = (f.vertices.row(a) - f.vertices.row(b)).norm();
      worst = std::max(worst, std::abs(lw / lf - 1));
    }
  CHECK(worst < 2e-3);  // chord vs arc only
  // the sheet follows z = a sin(2 pi x / lambda)
  for (int v = 0; v < w.num_vertices(); ++v)
    CHECK(std::abs(w.vertices(v, 2) - 0.1 * std::sin(2 * kPi * w.vertices(v, 0))) < 1e-12);
}

TEST_CASE("arm tips are intrinsically congruent, straight and bent", "[shape_generators]") {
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

TEST_CASE("tripod tips: identical arms are congruent, distinct arms are not", "[shape_generators]") {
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
  CHECK(d[1] > 1.2 * d[0]);  // measured 1.43
  CHECK(d[2] > 1.2 * d[1]);  // measured 1.29
}

TEST_CASE("arms_body rejects impossible designs", "[shape_generators]") {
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
