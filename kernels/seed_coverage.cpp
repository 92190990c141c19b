#include "kernels/seed_coverage.h"

#include <cmath>
#include <stdexcept>

#include "kernels/angles.h"
#include "kernels/errors.h"

namespace rsym {

SeedCoverage::SeedCoverage(const GeodesicTable& table, const SeedCoverageOptions& options)
    : table_(table), options_(options), mapped_(table.num_rows()) {
  // A tolerance of 0 is valid: on a mesh so coarse that no two samples are within the table
  // radius (a tetrahedron), the sample spacing, and with it the tolerance, is 0, and only a
  // seed with exactly the image f(s') is explained.
  if (!(options.position_tolerance >= 0) || !(options.angle_tolerance >= 0))
    throw std::invalid_argument("seed coverage: the position and angle tolerances must be finite and >= 0");
}

bool SeedCoverage::covers(const RegionGrowingSeed& seed) const {
  const int orientation = seed.orientation >= 0 ? 1 : -1;
  for (const MappedSample& m : mapped_[seed.source]) {
    if (m.orientation != orientation) continue;
    if (std::abs(std::remainder(m.frame_offset - seed.angle, kTwoPi)) > options_.angle_tolerance) continue;
    if (m.image == seed.target) return true;
    const int entry = table_.find(m.image, seed.target);
    if (entry >= 0 && table_.row(m.image).distance[entry] <= options_.position_tolerance) return true;
  }
  return false;
}

void SeedCoverage::add(const GrownRegion& grown) {
  const int orientation = grown.seed.orientation >= 0 ? 1 : -1;
  for (std::size_t i = 0; i < grown.region.size(); ++i)
    mapped_[grown.region[i]].push_back({grown.image[i], grown.frame_offset[i], orientation});
}

}  // namespace rsym
