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
// it: the centre s* nearest x and the map's rotation at s* (from the directions to the other
// centres c within r of x and to their images, with the map's orientation) predict f(x) in
// f(s*)'s tangent plane from x's polar coordinates at s*; among the samples near that point the
// one that best keeps d(y, f(c)) = d(x, c) over up to `max_references` centres (spread over
// their ranks by distance from x) is the image. The pairs list f and f^-1 under one map id; the
// centres whose images do not lie where f(s*)'s neighbourhood puts them (|d(f(s*), f(c)) -
// d(s*, c)| above r / 2, or f(c) beyond f(s*)'s row) are taken for the other direction, so x is
// placed at most twice per map beside its own pair images. Where x lies in a single disk of the
// map, the map's centres within r of that disk's centre (where its neighbourhood puts them) fix
// the rotation; a map with no other centre there places nothing (its rotation is unknown).
#pragma once

#include <vector>

#include "kernels/geodesic_table.h"

namespace rsym {

struct DiskImageOptions {
  double radius = 0;        // r (mesh units): the disks' radius; required, > 0, at most R_t / 2
  int max_references = 8;   // disk centres of one map used to place an image
};

// pair_sample, pair_image, pair_map: the P symmetric pairs (/discrete/pairs), pair p mapping the
// disk of pair_sample[p] onto that of pair_image[p] under map id pair_map[p]; map_orientation:
// per map id (/discrete/maps), +1 orientation preserving, -1 reversing.
// For each sample of `queries` (S indices into the table's rows), the distinct image samples of
// it under every mapped disk that contains it (see the file comment), increasing; a query that
// is itself a disk centre keeps its own pair images exactly. Empty where no mapped disk
// contains the query. table: the geodesic table the pairs were found on (R_t >= 2 r).
// Work: per query, the pairs of the samples within r of it; per map reaching it, a consistency
// test of its centres against each anchor (two lookups each) and one pass over f(s*)'s row,
// with max_references lookups per candidate near the predicted point. Queries run
// in parallel; the result does not depend on the thread count.
// table must hold angles (not keep_only_distances). Throws std::invalid_argument on a bad option,
// columns of different lengths, a sample or map index out of range, or an orientation not +-1.
std::vector<std::vector<int>> mapped_disk_images(const GeodesicTable& table, const std::vector<int>& pair_sample,
                                                 const std::vector<int>& pair_image, const std::vector<int>& pair_map,
                                                 const std::vector<int>& map_orientation,
                                                 const std::vector<int>& queries, const DiskImageOptions& options);

}  // namespace rsym
