// Discrete (epsilon, r)-symmetries by isometric region growing (paper Section 4.1, after
// Brunton et al. 2014): a seed (s, t, direction pair, orientation) fixes a candidate isometry
// f; the region V grows outward from s while every checked pair of samples keeps
// |d(x_i, x_j) - d(f(x_i), f(x_j))| <= epsilon (Eq. 2). Every s' in V whose whole r-disk lies
// in V, and inside whose disk every pair of samples keeps Eq. 2 (checked exhaustively, since
// growth checks each sample against a subset), is (epsilon, r)-symmetric with f(s').
//
// Everything works on samples and the local geodesic table (rows within R_t = 2r): a point x
// is predicted through the log map of its nearest mapped neighbour a (polar coordinates of x
// at a, rotated by a's frame offset into f(a)'s frame, read back through f(a)'s log map),
// then refined against up to `max_checks` mapped samples around x: among the samples nearest
// the prediction, the first whose best sub-sample offset (a 2x2 least-squares fit of the
// linearized distances d(exp_y(delta), z) ~ d(y, z) - u_yz . delta) keeps every checked pair
// within epsilon becomes the image. Pairs farther apart than R_t
// are not checked: every pair inside one r-disk is within 2r, which is what Definition 2 needs.
// A sample that fails is tried again, with no cap, whenever another sample within retry_radius
// (r) of it joins V; two points of V may fit at the same image sample (their images are
// surface points).
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/discrete_candidates.h"
#include "kernels/geodesic_table.h"

namespace rsym {

struct RegionGrowingOptions {
  double radius = 0;             // r in mesh units (required): the disks that must fit in V
  double table_radius = 0;       // R_t of the rows (required), normally 2 r
  double epsilon = 0;            // stretch tolerance of Eq. 2 in mesh units (required)
  double spacing = 0;            // the samples' spacing (effective_sample_spacing; required)
  double match_tolerance = 0;    // a chosen image may lie at most this far from the predicted
                                 // point in the target's log-map plane (0: 2 epsilon)
  int max_checks = 32;           // mapped samples each new point is checked against, spread
                                 // evenly over their distances (near and far)
  int candidates_per_point = 4;  // samples nearest the prediction that are tried
  int max_region = 4000;         // stop after this many mapped samples (0: unlimited); a cost
                                 // bound, rsym detect's --max-region
  double retry_radius = 0;       // a rejected sample is tried again when a sample joins V within
                                 // this distance of it (mesh units; 0: radius)
  bool verify_disks = true;      // report a disk only if every pair of samples in it keeps
                                 // Eq. 2; false reports every disk inside V (growth checked
                                 // each sample against max_checks mapped samples only)
  double max_growth_distance = 0;  // grow only to this distance from the seed along the front
                                   // (mesh units; 0: unlimited). A cost bound: the pairs are the
                                   // samples whose r-disk lies in V, so V must reach >= 2 r.
};

// One grown map: region[i] is mapped to image[i].
struct GrownRegion {
  RegionGrowingSeed seed;
  std::vector<int> region;        // samples of V, in order of growth (region[0] = seed.source)
  std::vector<int> image;         // f of each: the sample nearest the image point f(x)
  std::vector<int> fitted_image;  // the sample y each image was fitted at: f(x) = exp_y(offset)
  std::vector<float> stretch;     // largest checked stretch of each sample when it was added
  std::vector<float> frame_offset;  // rotation from each sample's tangent frame into its image's
                                    // (radians; region[0]'s is seed.angle)
  std::vector<float> image_offset;  // 2 per sample: f(x) = exp_y(offset), y = fitted_image, in
                                    // y's frame
  double max_stretch = 0;         // over the whole region
};

// (epsilon, r)-symmetric sample pair of a grown map: the r-disk of `sample` lies in V.
struct SymmetricSamplePair {
  int sample;
  int image;
  float stretch;  // largest stretch recorded over the disk of `sample`
};

// Reusable per-thread workspace (sized once for S samples, reset sparsely per seed). It reads
// the table, which every thread's solver shares, and keeps a reference to it.
class RegionGrowingSolver {
 public:
  RegionGrowingSolver(const GeodesicTable& table, const RegionGrowingOptions& options);

  GrownRegion grow(const RegionGrowingSeed& seed);

  // The pairs (s', f(s')) of `region` whose r-disk around s' lies entirely in V and (with
  // verify_disks) keeps Eq. 2 for every pair of samples in it, and their inverses (f(s'), s'),
  // sorted by (sample, image). `grown` must come from this solver's table.
  std::vector<SymmetricSamplePair> symmetric_pairs(const GrownRegion& region) const;

 private:
  void reset();

  const GeodesicTable& table_;
  RegionGrowingOptions options_;
  std::vector<int> image_of_;       // S: f(x) or -1
  std::vector<double> frame_offset_;  // S: rotation from x's frame into f(x)'s frame
  // S x 2: f(x) = exp_y(offset) with y = image_of_[x], in y's tangent frame. Images are points
  // of the surface, not samples: snapping them to samples would add up to half a spacing of
  // error to every distance, more than the asymmetry of many real symmetries.
  std::vector<double> image_offset_;
  std::vector<char> tried_;         // S: the sample has been tried (and rejected, unless mapped)
  std::vector<char> retry_queued_;  // S: a sample joined V near it since its last try
  static constexpr double kUnqueued = 1e300;
  std::vector<double> best_key_;    // S: least queued key of a sample not tried yet
  std::vector<int> touched_;
  struct QueueEntry {
    double key;
    int sample;
    bool operator<(const QueueEntry& o) const { return key > o.key || (key == o.key && sample > o.sample); }
  };
  std::vector<QueueEntry> queue_;
  struct FitRow {
    double ux, uy, c;  // one linearized distance residual c + (ux, uy) . delta
  };
  std::vector<FitRow> fit_;
};

// d(f(x_a), f(x_b)) for the entries ia, ib of grown.region, from the image points
// exp_y(offset) linearized about their fitted samples (the growth's own distance model);
// false when the fitted samples are farther apart than the rows reach (R_t).
bool image_point_distance(const GeodesicTable& table, const GrownRegion& grown, int ia, int ib,
                          double& distance);

}  // namespace rsym
