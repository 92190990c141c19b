// Accuracy of rsym's local geodesic distances and log-map directions (required: median relative
// distance error <= 0.5 %, 95th percentile <= 2 %; direction median <= 0.5 degree, 95th
// percentile <= 3 degrees, for pairs at least 3 edge lengths apart), against analytic
// geodesics and CGAL's exact Surface_mesh_shortest_path; and determinism of the table.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <cstdio>
#include <fstream>

#include <tbb/global_control.h>

#include "io/mesh_reader.h"
#include "kernels/geodesic_table.h"
#include "kernels/mesh_validation.h"
#include "kernels/shape_generators.h"
#include "tests/support/cgal_reference.h"
#include "tests/support/geodesic_checks.h"
#include "tests/support/test_paths.h"

using namespace rsym;
using rsym::testing::ErrorStatistics;
using rsym::testing::ReferenceGeodesic;

namespace {

HalfedgeMesh oriented(const TriangleMesh& mesh) { return HalfedgeMesh(validate_and_orient(mesh).mesh); }

void require_issue_accuracy(const ErrorStatistics& stats, const char* shape) {
  std::printf("%-28s pairs %7zu  distance median %.4f %% p95 %.4f %%  direction median %.3f deg p95 %.3f deg\n",
              shape, stats.pairs(), 100 * stats.distance_median(), 100 * stats.distance_p95(),
              stats.direction_median(), stats.direction_p95());
  REQUIRE(stats.pairs() > 1000);
  CHECK(stats.distance_median() <= 0.005);
  CHECK(stats.distance_p95() <= 0.02);
  CHECK(stats.direction_median() <= 0.5);
  CHECK(stats.direction_p95() <= 3.0);
}

// Sources away from the boundary of open shapes, so every reference geodesic is interior.
std::vector<int> interior_sources(const HalfedgeMesh& mesh, int count,
                                  const std::function<bool(const Eigen::Vector3d&)>& keep) {
  std::vector<int> sources;
  for (int v : rsym::testing::spread_sources(mesh.num_vertices(), 20 * count)) {
    if (keep(mesh.position(v))) sources.push_back(v);
    if (static_cast<int>(sources.size()) == count) break;
  }
  return sources;
}

// Reference geodesics of a flat convex mesh: straight segments.
std::function<std::vector<ReferenceGeodesic>(int, const std::vector<int>&)> straight_lines(const HalfedgeMesh& mesh) {
  return [&mesh](int source, const std::vector<int>& targets) {
    std::vector<ReferenceGeodesic> out;
    for (int v : targets) {
      const Eigen::Vector3d d = mesh.position(v) - mesh.position(source);
      out.push_back({d.norm(), d});
    }
    return out;
  };
}

ErrorStatistics exact_oracle_errors(const TriangleMesh& input, int num_sources, double max_distance) {
  const MeshValidationResult valid = validate_and_orient(input);
  const HalfedgeMesh mesh(valid.mesh);
  ErrorStatistics stats;
  rsym::testing::accumulate_errors(
      mesh, rsym::testing::spread_sources(mesh.num_vertices(), num_sources), max_distance,
      3 * mesh.mean_edge_length(),
      [&](int source, const std::vector<int>& targets) {
        const auto exact = reference::exact_geodesics_from_vertex(valid.mesh, source, targets);
        std::vector<ReferenceGeodesic> out;
        for (std::size_t j = 0; j < targets.size(); ++j)
          out.push_back({exact.distance[j], exact.first_direction[j]});
        return out;
      },
      stats);
  return stats;
}

}  // namespace

TEST_CASE("geodesics match great circles on a sphere", "[geodesics][analytic]") {
  const double radius = 1.0;
  const HalfedgeMesh mesh = oriented(icosphere(radius, 5000));
  ErrorStatistics stats;
  rsym::testing::accumulate_errors(
      mesh, rsym::testing::spread_sources(mesh.num_vertices(), 30), 1.2, 3 * mesh.mean_edge_length(),
      [&](int source, const std::vector<int>& targets) {
        const Eigen::Vector3d p = mesh.position(source).normalized();
        std::vector<ReferenceGeodesic> out;
        for (int v : targets) {
          const Eigen::Vector3d q = mesh.position(v).normalized();
          out.push_back({radius * std::acos(std::clamp(p.dot(q), -1.0, 1.0)), q - p.dot(q) * p});
        }
        return out;
      },
      stats);
  require_issue_accuracy(stats, "sphere (analytic)");
}

TEST_CASE("geodesics are straight lines on a plane patch", "[geodesics][analytic]") {
  const HalfedgeMesh mesh = oriented(plane_patch(2.0, 1.0, 5000));
  ErrorStatistics stats;
  // A convex patch: straight segments are the geodesics, boundary or not.
  rsym::testing::accumulate_errors(
      mesh, rsym::testing::spread_sources(mesh.num_vertices(), 30), 0.6, 3 * mesh.mean_edge_length(),
      straight_lines(mesh),
      stats);
  require_issue_accuracy(stats, "plane patch (analytic)");
}

TEST_CASE("geodesics are helices on a cylinder", "[geodesics][analytic]") {
  const double radius = 0.5, height = 2.0;
  const HalfedgeMesh mesh = oriented(cylinder(radius, height, 6000));
  const double max_distance = 0.8;
  // Sources far enough from the rims that no geodesic within max_distance reaches them.
  const auto z_of = [&](const Eigen::Vector3d& p) { return p.z(); };
  double z_min = 1e9, z_max = -1e9;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    z_min = std::min(z_min, z_of(mesh.position(v)));
    z_max = std::max(z_max, z_of(mesh.position(v)));
  }
  const std::vector<int> sources = interior_sources(mesh, 30, [&](const Eigen::Vector3d& p) {
    return p.z() > z_min + max_distance && p.z() < z_max - max_distance;
  });
  REQUIRE(sources.size() >= 10);
  ErrorStatistics stats;
  rsym::testing::accumulate_errors(
      mesh, sources, max_distance, 3 * mesh.mean_edge_length(),
      [&](int source, const std::vector<int>& targets) {
        const Eigen::Vector3d p = mesh.position(source);
        const double theta_p = std::atan2(p.y(), p.x());
        const Eigen::Vector3d e_theta(-std::sin(theta_p), std::cos(theta_p), 0), e_z(0, 0, 1);
        std::vector<ReferenceGeodesic> out;
        for (int v : targets) {
          const Eigen::Vector3d q = mesh.position(v);
          double dtheta = std::atan2(q.y(), q.x()) - theta_p;
          dtheta = std::remainder(dtheta, 2 * M_PI);  // the shorter way round
          const double arc = radius * dtheta, dz = q.z() - p.z();
          out.push_back({std::hypot(arc, dz), arc * e_theta + dz * e_z});
        }
        return out;
      },
      stats);
  require_issue_accuracy(stats, "cylinder (analytic)");
}

TEST_CASE("geodesics match CGAL's exact shortest paths on curved meshes", "[geodesics][exact]") {
  // Small meshes: the exact solver costs about a second per source at 10k vertices.
  SECTION("torus") { require_issue_accuracy(exact_oracle_errors(torus(1.0, 0.4, 2500), 8, 0.9), "torus (exact CGAL)"); }
  SECTION("bumpy sphere") {
    require_issue_accuracy(exact_oracle_errors(bumpy_sphere(1.0, 12, 0.15, 7, 2500), 8, 0.9),
                           "bumpy sphere (exact CGAL)");
  }
  SECTION("triaxial ellipsoid") {
    require_issue_accuracy(exact_oracle_errors(ellipsoid(1.2, 0.9, 0.6, 2500), 8, 0.9),
                           "ellipsoid (exact CGAL)");
  }
}

TEST_CASE("geodesics match CGAL's exact shortest paths on benchmark meshes", "[geodesics][exact][data]") {
  for (const char* relative : {"/../shared/datasets/tosca_isometric/vtx_5k/cat0.off",
                               "/../shared/datasets/watertight/Meshes/121.off"}) {
    const std::string path = std::string(rsym_test::source_dir()) + relative;
    if (!std::ifstream(path)) {
      WARN("benchmark mesh not found, skipped: " << path);
      continue;
    }
    TriangleMesh mesh = read_mesh(path).mesh;
    // Scale to area 100 as the engine does, and use the engine's default R_t = 0.2 R.
    const HalfedgeMesh unscaled(validate_and_orient(mesh).mesh);
    mesh.vertices *= std::sqrt(100.0 / unscaled.total_area());
    const double table_radius = 0.2 * std::sqrt(100.0 / M_PI);
    require_issue_accuracy(exact_oracle_errors(mesh, 6, table_radius), relative);
  }
}

TEST_CASE("the geodesic table is bitwise identical for 1 and 2 threads", "[geodesics][determinism]") {
  const HalfedgeMesh mesh = oriented(bumpy_sphere(1.0, 12, 0.15, 3, 4000));
  std::vector<int> samples;
  for (int v = 0; v < mesh.num_vertices(); v += 2) samples.push_back(v);
  GeodesicTable one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = compute_geodesic_table(mesh, samples, {0.5, 64});
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = compute_geodesic_table(mesh, samples, {0.5, 64});
  }
  REQUIRE(one.num_entries() > 10000);
  REQUIRE(one.num_blocks() == two.num_blocks());
  for (int b = 0; b < one.num_blocks(); ++b) {
    const GeodesicTable::BlockEntries x = one.block_entries(b), y = two.block_entries(b);
    REQUIRE(x.neighbor.size() == y.neighbor.size());
    CHECK(std::equal(x.neighbor.begin(), x.neighbor.end(), y.neighbor.begin()));
    CHECK(std::memcmp(x.distance.data(), y.distance.data(), 4 * x.distance.size()) == 0);
    CHECK(std::memcmp(x.direction, y.direction, 8 * x.distance.size()) == 0);
  }
  for (int i = 0; i < one.num_rows(); ++i)
    CHECK(std::memcmp(one.row(i).angle.data(), two.row(i).angle.data(), 4 * one.row(i).size()) == 0);
}

TEST_CASE("the geodesic table is nearly symmetric and sorted", "[geodesics]") {
  const HalfedgeMesh mesh = oriented(torus(1.0, 0.4, 3000));
  std::vector<int> samples(mesh.num_vertices());
  std::iota(samples.begin(), samples.end(), 0);
  const double max_distance = 0.6;
  const GeodesicTable table = compute_geodesic_table(mesh, samples, {max_distance});
  auto lookup = [&](int i, int k) -> double {
    const int entry = table.find(i, k);
    return entry >= 0 ? table.row(i).distance[entry] : -1.0;
  };
  double worst = 0;
  int missing = 0;
  for (int i = 0; i < table.num_rows(); ++i) {
    const GeodesicTable::Row& row = table.row(i);
    REQUIRE(std::is_sorted(row.neighbor.begin(), row.neighbor.end()));
    for (std::size_t j = 0; j < row.size(); ++j) {
      const int k = row.neighbor[j];
      REQUIRE(k != i);
      REQUIRE(row.distance[j] <= max_distance);
      const double back = lookup(k, i);
      if (back < 0) {
        ++missing;  // only possible right at the cut-off
        CHECK(row.distance[j] > 0.99 * max_distance);
      } else {
        worst = std::max(worst, std::abs(back - row.distance[j]) / row.distance[j]);
      }
    }
  }
  std::printf("torus table: %lld entries, worst asymmetry %.4f %%, one-sided pairs %d\n",
              table.num_entries(), 100 * worst, missing);
  CHECK(worst < 0.01);
}

TEST_CASE("distances between connected components are infinite, never zero", "[geodesics]") {
  TriangleMesh a = icosphere(1.0, 600), b = icosphere(1.0, 600);
  TriangleMesh both;
  both.vertices.resize(a.num_vertices() + b.num_vertices(), 3);
  both.vertices << a.vertices, (b.vertices.rowwise() + Eigen::RowVector3d(3.0, 0, 0));
  both.faces.resize(a.num_faces() + b.num_faces(), 3);
  both.faces << a.faces, (b.faces.array() + a.num_vertices()).matrix();
  const HalfedgeMesh mesh = oriented(both);
  REQUIRE(mesh.num_components() == 2);
  LocalGeodesicSolver solver(mesh);
  solver.solve(0, 100.0);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (mesh.component_of_vertex(v) == mesh.component_of_vertex(0)) {
      CHECK(std::isfinite(solver.distance(v)));
    } else {
      CHECK(std::isinf(solver.distance(v)));
    }
  }
  CHECK(static_cast<int>(solver.reached().size()) == a.num_vertices());
}

TEST_CASE("geodesics are exact on a jittered flat grid", "[geodesics][analytic]") {
  // Irregular triangles with obtuse corners: plain fast marching overestimates here; the
  // label-correcting update must recover straight-line distances to round-off.
  const int n = 50;
  TriangleMesh grid;
  grid.vertices.resize(n * n, 3);
  grid.faces.resize(2 * (n - 1) * (n - 1), 3);
  const double h = 1.0 / (n - 1);
  std::uint64_t state = 12345;
  auto jitter = [&] {  // deterministic in [-1, 1]
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 4503599627370496.0 - 1.0;
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const bool interior = i > 0 && i < n - 1 && j > 0 && j < n - 1;
      grid.vertices.row(i * n + j) << i * h + (interior ? 0.3 * h * jitter() : 0),
          j * h + (interior ? 0.3 * h * jitter() : 0), 0;
    }
  int f = 0;
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j, b = (i + 1) * n + j, c = (i + 1) * n + j + 1, d = i * n + j + 1;
      grid.faces.row(f++) << a, b, c;
      grid.faces.row(f++) << a, c, d;
    }
  const HalfedgeMesh mesh = oriented(grid);
  const std::vector<int> sources = interior_sources(mesh, 20, [](const Eigen::Vector3d& p) {
    return p.x() > 0.3 && p.x() < 0.7 && p.y() > 0.3 && p.y() < 0.7;
  });
  ErrorStatistics stats;
  rsym::testing::accumulate_errors(
      mesh, sources, 0.28, 3 * mesh.mean_edge_length(),
      straight_lines(mesh),
      stats);
  require_issue_accuracy(stats, "jittered flat grid");
  CHECK(ErrorStatistics::quantile(stats.relative_distance, 1.0) < 1e-9);
  CHECK(ErrorStatistics::quantile(stats.direction_degrees, 1.0) < 1e-6);
}

TEST_CASE("the wavy sheet has the distances of its flat domain (intrinsic)", "[geodesics]") {
  // z = a sin x is developable: unrolled, it is the flat domain with the same connectivity.
  const HalfedgeMesh sheet = oriented(wavy_sheet(2.0, 1.0, 0.1, 1.0, 5000));
  const HalfedgeMesh flat = oriented(wavy_sheet_flat_domain(2.0, 1.0, 0.1, 1.0, 5000));
  REQUIRE(sheet.num_vertices() == flat.num_vertices());
  LocalGeodesicSolver on_sheet(sheet), on_flat(flat);
  double worst = 0;
  for (int source : rsym::testing::spread_sources(sheet.num_vertices(), 20)) {
    on_sheet.solve(source, 0.4);
    on_flat.solve(source, 0.4);
    for (int v : on_flat.reached()) {
      if (on_flat.distance(v) < 3 * flat.mean_edge_length()) continue;
      worst = std::max(worst, std::abs(on_sheet.distance(v) - on_flat.distance(v)) / on_flat.distance(v));
    }
  }
  std::printf("wavy sheet vs flat domain: worst relative distance difference %.3g\n", worst);
  // The sheet's chords differ from the flat arcs by the polygonal approximation (~1e-3).
  CHECK(worst < 5e-3);
}
