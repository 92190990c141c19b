// The images of a point under the (epsilon, r)-symmetric disks that contain it.
//
// An (epsilon, r)-symmetric pair (s, f(s)) of region growing (isometric_region_growing.h, paper
// Section 4.1, Definition 2) says more than where s goes: the whole disk D(s, r) lies in the
// grown region V and f maps it onto D(f(s), r) with stretch at most epsilon. A point x of that
// disk therefore has the image f(x), even when x is not itself the centre of a symmetric disk
// (near a tentacle tip, where V ends within r of the tip, no disk centred at the tip lies in V,
// yet the tip lies in the disks of its neighbours). This is the answer to "where can x go":
// one image per map whose symmetric disks contain x.
//
// The results file keeps the pairs, not the regions, so f(x) is placed from the disk centres
// of the same map around x, as region growing places a new point from the mapped points around
// it (Eq. 2): for the map's centres c within r of x (at most `max_references`, spread over their
// distances from x), the image is the sample y near f(s*) (s* the centre nearest x) that
// minimizes sum_c (d(y, f(c)) - d(x, c))^2, all distances read from the geodesic table. The
// pairs list f and f^-1 under one map id; the centres whose images do not lie where f(s*)'s
// neighbourhood puts them (|d(f(s*), f(c)) - d(s*, c)| above r / 2) belong to the other
// direction and are left out, and x is placed once per direction of a map that reaches it.
#pragma once

#include <vector>

#include "kernels/geodesic_table.h"

namespace rsym {

struct DiskImageOptions {
  double radius = 0;        // r (mesh units): the disks' radius; required, > 0, at most R_t / 2
  int max_references = 8;   // disk centres of one map used to place an image
};

// pair_sample, pair_image, pair_map: the P symmetric pairs (/discrete/pairs), pair p mapping the
// disk of pair_sample[p] onto that of pair_image[p] under map id pair_map[p].
// For each sample of `queries` (S indices into the table's rows), the distinct image samples of
// it under every mapped disk that contains it (see the file comment), increasing; a query that
// is itself a disk centre keeps its own pair images exactly. Empty where no mapped disk
// contains the query. table: the geodesic table the pairs were found on (R_t >= 2 r).
// Work: per query, the pairs of the samples within r of it, and per map reaching it one
// search over the row of f(s*) with max_references table lookups per candidate. Queries run
// in parallel; the result does not depend on the thread count.
// Throws std::invalid_argument on a bad option, columns of different lengths, or a sample
// index out of range.
std::vector<std::vector<int>> mapped_disk_images(const GeodesicTable& table, const std::vector<int>& pair_sample,
                                                 const std::vector<int>& pair_image, const std::vector<int>& pair_map,
                                                 const std::vector<int>& queries, const DiskImageOptions& options);

}  // namespace rsym
