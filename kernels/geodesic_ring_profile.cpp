#include "kernels/geodesic_ring_profile.h"

#include <algorithm>
#include <cmath>

#include "kernels/errors.h"
#include "kernels/wave_kernel.h"

namespace rsym {

std::vector<double> geodesic_ring_profile(const GeodesicTable::Row& row, double max_distance, int rings) {
  if (!(max_distance > 0) || rings <= 0)
    throw InvalidInputException("geodesic_ring_profile: max_distance and rings must be > 0");
  std::vector<double> profile(static_cast<std::size_t>(rings), 0.0);
  const double rings_per_distance = rings / max_distance;
  for (float d : row.distance) {
    // Ring j holds (j R_t / rings, (j + 1) R_t / rings]; a distance at R_t (or a hair above it
    // from float rounding) belongs to the last ring.
    const int j = static_cast<int>(std::ceil(d * rings_per_distance)) - 1;
    ++profile[static_cast<std::size_t>(std::clamp(j, 0, rings - 1))];
  }
  return profile;
}

double ring_profile_distance(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw InvalidInputException("ring_profile_distance: profiles differ in size");
  // The same relative L2 distance as the WKS's, computed by it.
  const auto as_vector = [](const std::vector<double>& p) {
    return Eigen::Map<const Eigen::VectorXd>(p.data(), static_cast<Eigen::Index>(p.size())).eval();
  };
  return wave_kernel_signature_distance(as_vector(a), as_vector(b));
}

}  // namespace rsym
