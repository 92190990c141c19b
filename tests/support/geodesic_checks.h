// Shared helpers of the geodesic accuracy tests: error statistics of rsym's local geodesics
// against a reference (analytic formulas or CGAL's exact shortest paths).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "kernels/geodesic_table.h"

namespace rsym::testing {

struct ErrorStatistics {
  std::vector<double> relative_distance;  // |d - d_ref| / d_ref
  std::vector<double> direction_degrees;  // |angle - angle_ref|, wrapped

  static double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0;
    std::sort(values.begin(), values.end());
    return values[static_cast<std::size_t>(q * (values.size() - 1))];
  }
  double distance_median() const { return quantile(relative_distance, 0.5); }
  double distance_p95() const { return quantile(relative_distance, 0.95); }
  double direction_median() const { return quantile(direction_degrees, 0.5); }
  double direction_p95() const { return quantile(direction_degrees, 0.95); }
  std::size_t pairs() const { return relative_distance.size(); }
};

inline double wrapped_degrees(double a, double b) {
  const double pi = 3.14159265358979323846;
  double d = std::fmod(a - b, 2 * pi);
  if (d > pi) d -= 2 * pi;
  if (d < -pi) d += 2 * pi;
  return std::abs(d) * 180 / pi;
}

// Reference for one (source, target) vertex pair: the distance and the 3D direction at the
// source of the geodesic to the target (any length; projected into the source's frame).
struct ReferenceGeodesic {
  double distance;
  Eigen::Vector3d direction;
};

// Runs rsym's solver from each source up to max_distance and compares every reached vertex
// at least min_distance away with reference(source, target).
inline void accumulate_errors(const HalfedgeMesh& mesh, const std::vector<int>& sources,
                              double max_distance, double min_distance,
                              const std::function<std::vector<ReferenceGeodesic>(
                                  int source, const std::vector<int>& targets)>& reference,
                              ErrorStatistics& stats) {
  LocalGeodesicSolver solver(mesh);
  for (int source : sources) {
    solver.solve(source, max_distance);
    std::vector<int> targets;
    for (int v : solver.reached())
      if (solver.distance(v) >= min_distance && solver.distance(v) <= max_distance) targets.push_back(v);
    const std::vector<ReferenceGeodesic> expected = reference(source, targets);
    for (std::size_t j = 0; j < targets.size(); ++j) {
      const int v = targets[j];
      if (!(expected[j].distance >= min_distance)) continue;
      stats.relative_distance.push_back(std::abs(solver.distance(v) - expected[j].distance) /
                                        expected[j].distance);
      stats.direction_degrees.push_back(wrapped_degrees(
          solver.source_angle(v), mesh.tangent_angle_of_vector(source, expected[j].direction)));
    }
  }
}

// Deterministic, spread-out source vertices.
inline std::vector<int> spread_sources(int num_vertices, int count) {
  std::vector<int> sources;
  for (int i = 0; i < count; ++i)
    sources.push_back(static_cast<int>((static_cast<long long>(i) * 7919 + 13) % num_vertices));
  return sources;
}

}  // namespace rsym::testing
