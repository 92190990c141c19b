#include "kernels/farthest_point_order.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "kernels/local_geodesics.h"

namespace rsym {

FarthestPointOrder farthest_point_order(const HalfedgeMesh& mesh, const std::vector<int>& points, int count) {
  if (count < 1) throw std::invalid_argument("farthest_point_order: count must be >= 1");
  FarthestPointOrder result;
  if (points.empty()) return result;
  const double unlimited = std::numeric_limits<double>::infinity();
  const std::size_t num_points = points.size();
  std::vector<double> nearest(num_points, unlimited);  // distance to the nearest chosen point
  LocalGeodesicSolver solver(mesh);
  result.order.push_back(0);
  while (true) {
    solver.solve(points[static_cast<std::size_t>(result.order.back())], unlimited);
    std::vector<double> d(num_points);
    for (std::size_t i = 0; i < num_points; ++i) {
      d[i] = solver.distance(points[i]);
      nearest[i] = std::min(nearest[i], d[i]);
    }
    result.distance.push_back(std::move(d));
    if (static_cast<int>(result.order.size()) == count) break;
    int farthest = -1;  // unreached points (other components) cannot be chosen
    for (std::size_t i = 0; i < num_points; ++i)
      if (std::isfinite(nearest[i]) && (farthest < 0 || nearest[i] > nearest[static_cast<std::size_t>(farthest)]))
        farthest = static_cast<int>(i);
    if (farthest < 0 || nearest[static_cast<std::size_t>(farthest)] <= 0) break;
    result.order.push_back(farthest);
  }
  return result;
}

}  // namespace rsym
