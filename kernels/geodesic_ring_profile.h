// Geodesic ring profile of a sample: how many samples lie in each of `rings` equal rings of
// geodesic distance around it, out to max_distance (the geodesic table's R_t = 2 r). It ranks
// the kept (source, target) pairs of the discrete stage (Section 4.1) before the region
// growing; it is not in the paper.
//
// Why. An isometry preserves geodesic distances, so a source and its true image have the same
// profile up to the sampling, and the profile sees twice as far as the local WKS of the r-disk
// (wave_kernel.h). Under the growth budget only the best seeds of each source are grown
// (seed_order.h), so what matters is which of a source's k kept targets comes first. On the
// benchmark shapes (TOSCA, SCAPE, KIDS) the true target of a source comes first by this
// profile far more often than by WKS distance, because the r-disks of similar parts (a
// human's limbs) look alike and what tells them apart lies farther out (docs/DISCRETE.md,
// "Ranking a source's targets by their context").
//
// Counts stand for areas: the samples are about one spacing apart everywhere (Poisson disk
// sampling, or every vertex of a uniform mesh), so a ring's count is its area over s^2.
#pragma once

#include <vector>

#include "kernels/geodesic_table.h"

namespace rsym {

// row: the sample's geodesic table row (every sample within max_distance, any order).
// max_distance: R_t of the table (mesh units, > 0); rings: number of equal rings (> 0).
// Returns `rings` counts: entry j counts the neighbours k with
// j * R_t / rings < d(row, k) <= (j + 1) * R_t / rings (d = 0 falls into ring 0).
std::vector<double> geodesic_ring_profile(const GeodesicTable::Row& row, double max_distance, int rings);

// Scale-free distance ||a - b|| / (||a|| + ||b||) of two profiles of equal size (the WKS's,
// wave_kernel_signature_distance), in [0, 1]:
// 0 for equal profiles (and for two empty ones), 1 when exactly one is empty, at least
// 1/sqrt(2) when they have no ring in common. Scaling both by one factor (a denser sampling of
// the same surface) leaves it unchanged, as for the WKS distance.
double ring_profile_distance(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace rsym
