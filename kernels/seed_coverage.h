// Which region-growing seeds an already grown map explains (paper Section 4.1: every seed
// (s, t, direction pair, orientation) fixes a map f; seeds that fix the same f grow the same
// largest region V).
//
// A grown map f sends every s' of its region V to f(s') with a known frame rotation. A later
// seed (s', t', angle', orientation') with the same orientation, t' within position_tolerance
// of f(s') and angle' within angle_tolerance of f's rotation at s' fixes (to within the
// tolerances) the same map, so growing it again finds the same region and the same pairs.
// Skipping such seeds is what makes region growing affordable: on a shape with congruent parts
// (the arms body) most of the seeds that survive pruning grow, each growth is costly, and
// almost all of them are copies of a few dozen distinct maps (docs/DISCRETE.md, "Seed
// coverage").
#pragma once

#include <vector>

#include "kernels/angles.h"
#include "kernels/geodesic_table.h"
#include "kernels/isometric_region_growing.h"

namespace rsym {

struct SeedCoverageOptions {
  // Geodesic distance (mesh units) between t' and f(s') under which the targets agree.
  // Required (>= 0; 0 when the table has no two samples in range); the engine uses 2 sample spacings (the accuracy the tests ask of an image).
  double position_tolerance = 0;
  // Largest difference (radians) between angle' and f's frame rotation at s'. 30 degrees: the
  // seeds' alignments are refined to a few degrees (discrete_candidates.h), and distinct
  // alignments of one pair are at least angle_cluster_tolerance (10 degrees) apart, so a
  // twist that differs by more than 30 degrees is a different map.
  double angle_tolerance = 30.0 * kPi / 180.0;
};

class SeedCoverage {
 public:
  // table: the geodesic table (R_t >= position_tolerance), S rows; kept by reference.
  SeedCoverage(const GeodesicTable& table, const SeedCoverageOptions& options);

  // True when a map added earlier explains `seed` (see the file comment).
  bool covers(const RegionGrowingSeed& seed) const;

  // Records every (s', f(s'), rotation) of a grown map.
  void add(const GrownRegion& grown);

 private:
  struct MappedSample {
    int image;
    float frame_offset;
    int orientation;
  };
  const GeodesicTable& table_;
  SeedCoverageOptions options_;
  std::vector<std::vector<MappedSample>> mapped_;  // S: the images of each sample so far
};

}  // namespace rsym
