#include "kernels/seed_coverage.h"

#include <cmath>

#include "kernels/errors.h"

namespace rsym {

SeedCoverage::SeedCoverage(const std::vector<GeodesicRow>& rows, const SeedCoverageOptions& options)
    : rows_(rows), options_(options), mapped_(rows.size()) {
  if (!(options.position_tolerance > 0) || !(options.angle_tolerance >= 0))
    throw InvalidInputException("seed coverage: position_tolerance must be > 0 and angle_tolerance >= 0");
}

bool SeedCoverage::covers(const RegionGrowingSeed& seed) const {
  const int orientation = seed.orientation >= 0 ? 1 : -1;
  for (const MappedSample& m : mapped_[seed.source]) {
    if (m.orientation != orientation) continue;
    if (std::abs(std::remainder(m.frame_offset - seed.angle, 2 * M_PI)) > options_.angle_tolerance) continue;
    if (m.image == seed.target) return true;
    const int entry = find_in_row(rows_[m.image], seed.target);
    if (entry >= 0 && rows_[m.image].distance[entry] <= options_.position_tolerance) return true;
  }
  return false;
}

void SeedCoverage::add(const GrownRegion& grown) {
  const int orientation = grown.seed.orientation >= 0 ? 1 : -1;
  for (std::size_t i = 0; i < grown.region.size(); ++i)
    mapped_[grown.region[i]].push_back({grown.image[i], grown.frame_offset[i], orientation});
}

}  // namespace rsym
