#include "kernels/isometric_region_growing.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <stdexcept>

#include "kernels/angles.h"

namespace rsym {
namespace {

// Log-map coordinates d (cos a, sin a) of entry j at the row's sample, rounded to float as one
// product of the stored float distance and direction.
float log_map_x(const GeodesicTable::Row& row, std::size_t j) { return row.distance[j] * row.direction[2 * j]; }
float log_map_y(const GeodesicTable::Row& row, std::size_t j) { return row.distance[j] * row.direction[2 * j + 1]; }

}  // namespace

bool image_point_distance(const GeodesicTable& table, const GrownRegion& grown, int ia, int ib,
                          double& distance) {
  const int ya = grown.fitted_image[ia], yb = grown.fitted_image[ib];
  const double ax = grown.image_offset[2 * ia], ay = grown.image_offset[2 * ia + 1];
  const double bx = grown.image_offset[2 * ib], by = grown.image_offset[2 * ib + 1];
  if (ya == yb) {  // both offsets are in y's frame
    distance = std::hypot(ax - bx, ay - by);
    return true;
  }
  const GeodesicTable::Row& row_a = table.row(ya);
  const int ab = row_a.find(yb);
  if (ab < 0) return false;
  // d(exp_ya(a), exp_yb(b)) ~ d(ya, yb) - u_{ya->yb} . a - u_{yb->ya} . b, as in the growth's fit.
  distance = row_a.distance[ab] - row_a.direction[2 * ab] * ax - row_a.direction[2 * ab + 1] * ay;
  // u_{yb->ya} is (0, 0) where yb's row lacks ya: the term drops out.
  distance -= row_a.reverse_direction[2 * ab] * bx + row_a.reverse_direction[2 * ab + 1] * by;
  return true;
}

RegionGrowingSolver::RegionGrowingSolver(const GeodesicTable& table, const RegionGrowingOptions& options)
    : table_(table),
      options_(options),
      image_of_(table.num_rows(), -1),
      frame_offset_(table.num_rows(), 0.0),
      image_offset_(2 * static_cast<std::size_t>(table.num_rows()), 0.0),
      tried_(table.num_rows(), 0),
      retry_queued_(table.num_rows(), 0),
      best_key_(table.num_rows(), kUnqueued) {
  if (options_.match_tolerance <= 0) options_.match_tolerance = 2 * options_.epsilon;
  if (!table.has_reverse_directions())
    throw std::invalid_argument("RegionGrowingSolver: the table's reverse directions are not linked");
}

void RegionGrowingSolver::reset() {
  for (int x : touched_) {
    image_of_[x] = -1;
    tried_[x] = 0;
    retry_queued_[x] = 0;
    best_key_[x] = kUnqueued;
  }
  touched_.clear();
  queue_.clear();
}

GrownRegion RegionGrowingSolver::grow(const RegionGrowingSeed& seed) {
  reset();
  GrownRegion result;
  result.seed = seed;
  const int orientation = seed.orientation >= 0 ? 1 : -1;
  const double epsilon = options_.epsilon;
  const double table_radius = options_.table_radius;
  const double retry_radius = options_.retry_radius > 0 ? options_.retry_radius : options_.radius;

  auto map_sample = [&](int x, int y, double offset, float stretch, double dx, double dy) {
    image_of_[x] = y;
    frame_offset_[x] = offset;
    image_offset_[2 * x] = dx;
    image_offset_[2 * x + 1] = dy;
    result.region.push_back(x);
    result.image.push_back(y);
    result.fitted_image.push_back(y);
    result.stretch.push_back(stretch);
    result.frame_offset.push_back(static_cast<float>(offset));
    result.image_offset.push_back(static_cast<float>(dx));
    result.image_offset.push_back(static_cast<float>(dy));
    result.max_stretch = std::max<double>(result.max_stretch, stretch);
  };
  auto push_neighbours = [&](int x, double key) {
    const GeodesicTable::Row& row = table_.row(x);
    for (std::size_t j = 0; j < row.neighbor.size(); ++j) {
      const int k = row.neighbor[j];
      if (image_of_[k] >= 0) continue;
      double queued_key = key;
      if (tried_[k]) {
        // k has been rejected and x has just joined V within retry_radius of it, so k's nearest
        // checks and maybe its anchor differ: try k again, at x's key (next, before the front
        // moves on: a retry queued at k's own distance would come after growth has stopped for
        // the pinholes near V's edge). No cap on the retries: a capped sample stays a pinhole of
        // V, and one pinhole removes every pair whose r-disk contains it (docs/DISCRETE.md,
        // "Region growing"). A farther join only moves one of k's spread checks. One queued
        // retry covers all the joins until it is popped.
        if (retry_queued_[k] || row.distance[j] > retry_radius) continue;
        retry_queued_[k] = 1;
      } else {
        // Not tried yet: it is tried at its least key (its distance from the seed along the
        // front), so only an entry that lowers that key is queued.
        queued_key = key + row.distance[j];
        if (queued_key >= best_key_[k]) continue;
        if (best_key_[k] == kUnqueued) touched_.push_back(k);
        best_key_[k] = queued_key;
      }
      queue_.push_back({queued_key, k});
      std::push_heap(queue_.begin(), queue_.end());
    }
  };

  tried_[seed.source] = 1;
  best_key_[seed.source] = 0;
  touched_.push_back(seed.source);
  map_sample(seed.source, seed.target, seed.angle, 0.0f, 0.0, 0.0);
  push_neighbours(seed.source, 0.0);

  struct Check {
    double distance;  // d(x, b)
    int mapped;       // b
    int entry;        // b's index in x's row
  };
  std::vector<Check> checks;
  struct Candidate {
    double planar_error;
    int sample;
  };
  std::vector<Candidate> candidates;

  bool seed_disk_checked = false;
  while (!queue_.empty()) {
    if (options_.max_region > 0 && static_cast<int>(result.region.size()) >= options_.max_region) break;
    std::pop_heap(queue_.begin(), queue_.end());
    const QueueEntry top = queue_.back();
    queue_.pop_back();
    if (options_.max_growth_distance > 0 && top.key > options_.max_growth_distance) break;  // nearest first
    const int x = top.sample;
    // Once the front has passed the seed's own r-disk, that disk must be mapped whole: a seed
    // whose disk fails is a wrong alignment, and growing on from its fragments only costs time.
    if (!seed_disk_checked && top.key > options_.radius) {
      seed_disk_checked = true;
      const GeodesicTable::Row& seed_row = table_.row(seed.source);
      for (std::size_t j = 0; j < seed_row.neighbor.size(); ++j) {
        if (seed_row.distance[j] <= options_.radius && image_of_[seed_row.neighbor[j]] < 0) return result;
      }
    }
    if (image_of_[x] >= 0) continue;
    // Before its first try x may hold several entries (each lowered its key); after it, only
    // the retry queued by a later join counts (the stale entries would repeat an older test).
    if (tried_[x] && !retry_queued_[x]) continue;
    retry_queued_[x] = 0;
    tried_[x] = 1;

    // Mapped samples around x, nearest first: the anchor and the stretch checks.
    // Nearest first (x's row in distance order); then keep an evenly spread subset over the
    // distances: the far checks are what pin the rotation (a twist by dtheta moves a point at
    // distance d by d dtheta), the near ones the position.
    const GeodesicTable::Row& row_x = table_.row(x);
    checks.clear();
    const std::int32_t* order_x = row_x.by_distance;
    for (std::size_t i = 0; i < row_x.neighbor.size(); ++i) {
      const int j = order_x[i];
      const int b = row_x.neighbor[j];
      if (image_of_[b] >= 0) checks.push_back({row_x.distance[j], b, j});
    }
    if (checks.empty()) continue;
    if (checks.size() > static_cast<std::size_t>(options_.max_checks)) {
      const std::size_t total = checks.size(), keep = options_.max_checks;
      for (std::size_t i = 0; i < keep; ++i) checks[i] = checks[i * (total - 1) / (keep - 1)];
      checks.resize(keep);
    }

    // Prediction through the anchor's log map: x has polar coordinates (d, theta) at a; its
    // image has (d, orientation * theta + offset_a) at f(a). Within R_t of the seed the
    // anchor is the seed itself, whose frame offset is exact: predictions chained through
    // later anchors accumulate their errors, and on slippable stretches (an arm's tube)
    // the chain could slide.
    const int seed_entry = table_.find(seed.source, x);
    const int a = seed_entry >= 0 ? seed.source : checks.front().mapped;
    const int entry_ax = a == seed.source ? seed_entry : table_.find(a, x);
    if (entry_ax < 0) continue;  // x within R_t of a one way only: the cut-off
    const double d_ax = table_.row(a).distance[entry_ax];
    const double phi = orientation * table_.row(a).angle[entry_ax] + frame_offset_[a];
    const double px = d_ax * std::cos(phi), py = d_ax * std::sin(phi);
    const int fa = image_of_[a];
    const GeodesicTable::Row& row_fa = table_.row(fa);
    candidates.clear();
    // f(a) itself is a candidate image when x is very close to a.
    // (Squared planar errors while ranking; the tolerance test below squares too.)
    candidates.push_back({px * px + py * py, fa});
    // Only entries whose distance from f(a) is within match_tolerance of d(a, x) can lie
    // within match_tolerance of the prediction (|q - p| >= ||q| - |p||), and only those are
    // ever tried (below): scan that band of f(a)'s row in distance order. The slack covers
    // the float rounding of the stored coordinates; the top candidates within tolerance are
    // the same as from the whole row.
    const std::int32_t* order_fa = row_fa.by_distance;
    const double band = options_.match_tolerance + 1e-4 * table_radius;
    const std::size_t band_begin =
        std::lower_bound(order_fa, order_fa + row_fa.size(), static_cast<float>(d_ax - band),
                         [&row_fa](std::int32_t j, float d) { return row_fa.distance[j] < d; }) -
        order_fa;
    for (std::size_t i = band_begin; i < row_fa.size() && row_fa.distance[order_fa[i]] <= d_ax + band; ++i) {
      const int j = order_fa[i];
      const double ex = log_map_x(row_fa, j) - px, ey = log_map_y(row_fa, j) - py;
      candidates.push_back({ex * ex + ey * ey, row_fa.neighbor[j]});
    }
    const std::size_t num_candidates = std::min<std::size_t>(candidates.size(), options_.candidates_per_point);
    std::partial_sort(candidates.begin(), candidates.begin() + num_candidates, candidates.end(),
                      [](const Candidate& u, const Candidate& v) {
                        return u.planar_error < v.planar_error ||
                               (u.planar_error == v.planar_error && u.sample < v.sample);
                      });

    // Refinement: the samples nearest the prediction are tried in order of planar error,
    // and the first that stretches no checked pair by more than epsilon (Eq. 2) is the image.
    // The prediction, not the stretch, ranks them: with few samples mapped, many candidates
    // satisfy the checks, and ranking by stretch would let the map twist from the start.
    int best = -1;
    double best_worst = 0, best_dx = 0, best_dy = 0;
    const double max_offset = 0.75 * options_.spacing;
    for (std::size_t c = 0; c < num_candidates && best < 0; ++c) {
      const Candidate& candidate = candidates[c];
      if (candidate.planar_error > options_.match_tolerance * options_.match_tolerance) break;
      const int y = candidate.sample;
      // No sample-level injectivity: f(x) = exp_y(delta) is a point of the surface, and where
      // the target is sampled more sparsely than the source two points of V legitimately fit
      // at the same y (different delta). Requiring distinct y would leave pinholes wherever the
      // two samplings differ (on the arms' tips, for one). A fold is still bounded by Eq. 2:
      // two points of V can share an image only if they are within epsilon.
      const GeodesicTable::Row& row_y = table_.row(y);
      // Linearized residual of check b: e_b = c_b + u_{y->f(b)} . delta, with
      // c_b = d(x, b) - d(y, y_b) + u_{y_b->y} . delta_b (f(b) = exp_{y_b}(delta_b)).
      fit_.clear();
      bool missing_violation = false;
      for (const Check& check : checks) {
        const int yb = image_of_[check.mapped];
        const int entry = row_y.find(yb);
        if (entry < 0) {
          // d(y, f(b)) > R_t: a violation unless d(x, b) is within epsilon of R_t.
          if (table_radius - check.distance > epsilon) {
            missing_violation = true;
            break;
          }
          continue;
        }
        // u_{y_b->y} from y's own row (no access to y_b's); (0, 0) drops the term where
        // y_b's row lacks y.
        const float* u_back = row_y.reverse_direction + 2 * entry;
        const double c_b = check.distance - row_y.distance[entry] + (u_back[0] * image_offset_[2 * check.mapped] +
                                                                     u_back[1] * image_offset_[2 * check.mapped + 1]);
        const float* u = row_y.direction + 2 * entry;
        fit_.push_back({u[0], u[1], c_b});
      }
      if (missing_violation || fit_.empty()) continue;
      // Least squares with a small ridge (2x2): (A^T A + l I) delta = -A^T c.
      double a11 = 1e-6, a12 = 0, a22 = 1e-6, b1 = 0, b2 = 0;
      for (const FitRow& f : fit_) {
        a11 += f.ux * f.ux;
        a12 += f.ux * f.uy;
        a22 += f.uy * f.uy;
        b1 -= f.ux * f.c;
        b2 -= f.uy * f.c;
      }
      const double det = a11 * a22 - a12 * a12;
      double dx = (a22 * b1 - a12 * b2) / det, dy = (a11 * b2 - a12 * b1) / det;
      const double length = std::hypot(dx, dy);
      if (length > max_offset) {  // beyond half way to the next sample: not y's neighbourhood
        dx *= max_offset / length;
        dy *= max_offset / length;
      }
      double worst = 0;
      for (const FitRow& f : fit_) worst = std::max(worst, std::abs(f.c + f.ux * dx + f.uy * dy));
      if (worst <= epsilon) {
        best = y;
        best_worst = worst;
        best_dx = dx;
        best_dy = dy;
      }
    }
    if (best < 0) continue;  // x is outside V: the growth stops here

    // Frame offset at x from the directions to the checked samples: the circular mean of
    // angle(y -> f(b)) - orientation * angle(x -> b).
    std::complex<double> mean_rotation(0, 0);
    const GeodesicTable::Row& row_best = table_.row(best);
    for (const Check& check : checks) {
      const int from_y = row_best.find(image_of_[check.mapped]);
      if (from_y < 0) continue;
      mean_rotation += std::polar(1.0, static_cast<double>(row_best.angle[from_y]) - orientation * row_x.angle[check.entry]);
    }
    const double offset = std::abs(mean_rotation) > 0 ? wrap_angle(std::arg(mean_rotation))
                                                      : frame_offset_[a];
    map_sample(x, best, offset, static_cast<float>(best_worst), best_dx, best_dy);
    push_neighbours(x, top.key);
  }
  // The image point f(x) = exp_y(offset) can lie nearer another sample than the sample y it was
  // fitted at (offsets reach 0.75 spacings): report the nearest sample. Injectivity and the
  // stretch checks above work on (y, offset), which this leaves alone.
  for (std::size_t i = 0; i < result.region.size(); ++i) {
    const int y = result.image[i];
    const double ox = result.image_offset[2 * i], oy = result.image_offset[2 * i + 1];
    double nearest = ox * ox + oy * oy;
    int nearest_sample = y;
    const GeodesicTable::Row& row_y = table_.row(y);
    for (std::size_t j = 0; j < row_y.size(); ++j) {
      const double ex = log_map_x(row_y, j) - ox, ey = log_map_y(row_y, j) - oy;
      if (ex * ex + ey * ey < nearest) {
        nearest = ex * ex + ey * ey;
        nearest_sample = row_y.neighbor[j];
      }
    }
    result.image[i] = nearest_sample;
  }
  return result;
}

std::vector<SymmetricSamplePair> RegionGrowingSolver::symmetric_pairs(const GrownRegion& grown) const {
  const std::size_t num_samples = table_.num_rows();
  std::vector<int> index_in_region(num_samples, -1);
  for (std::size_t i = 0; i < grown.region.size(); ++i) index_in_region[grown.region[i]] = static_cast<int>(i);
  const double radius = options_.radius, epsilon = options_.epsilon;

  // Samples of V whose whole r-disk lies in V: the candidates of Definition 2.
  std::vector<char> candidate(num_samples, 0), in_some_disk(num_samples, 0);
  std::vector<int> candidates;
  for (const int s : grown.region) {
    const GeodesicTable::Row& row = table_.row(s);
    bool disk_inside = true;
    for (std::size_t j = 0; j < row.neighbor.size() && disk_inside; ++j)
      if (row.distance[j] <= radius && index_in_region[row.neighbor[j]] < 0) disk_inside = false;
    if (!disk_inside) continue;
    candidate[s] = 1;
    candidates.push_back(s);
    in_some_disk[s] = 1;
    for (std::size_t j = 0; j < row.neighbor.size(); ++j)
      if (row.distance[j] <= radius) in_some_disk[row.neighbor[j]] = 1;
  }

  // Growth checked each sample against at most max_checks mapped samples, so V can hold pairs
  // that break Eq. 2. Definition 2 needs every pair inside the disk: check every pair (a, b)
  // of samples that share some candidate's disk (d(a, b) <= 2 r), with the images' surface
  // points f(a) = exp_ya(delta_a) through the same linearization the growth used, and drop
  // each candidate whose disk holds a pair stretched by more than epsilon.
  if (options_.verify_disks) {
    // Pass 1: the stretched pairs among samples of the candidates' disks (rows reach 2 r; the
    // pair (a, b), a < b, is read from a's row as Definition 2's d(a, b)).
    std::vector<std::vector<int>> stretched(num_samples);
    for (const int a : grown.region) {
      if (!in_some_disk[a]) continue;
      const GeodesicTable::Row& row_a = table_.row(a);
      for (std::size_t j = 0; j < row_a.neighbor.size(); ++j) {
        const int b = row_a.neighbor[j];
        if (b < a || !in_some_disk[b] || row_a.distance[j] > 2 * radius) continue;
        double d_image = 0;
        const bool within_table = image_point_distance(table_, grown, index_in_region[a], index_in_region[b], d_image);
        const double d_source = row_a.distance[j];
        if (within_table ? std::abs(d_image - d_source) <= epsilon : options_.table_radius - d_source <= epsilon)
          continue;
        stretched[a].push_back(b);
        stretched[b].push_back(a);
      }
    }
    // Pass 2: a candidate fails if its disk (from its own row) holds both ends of one.
    std::vector<char> in_disk(num_samples, 0);
    std::vector<int> disk;
    for (const int s : candidates) {
      disk.assign(1, s);
      const GeodesicTable::Row& row = table_.row(s);
      for (std::size_t j = 0; j < row.neighbor.size(); ++j)
        if (row.distance[j] <= radius) disk.push_back(row.neighbor[j]);
      for (const int a : disk) in_disk[a] = 1;
      for (std::size_t i = 0; i < disk.size() && candidate[s]; ++i)
        for (const int b : stretched[disk[i]])
          if (in_disk[b]) {
            candidate[s] = 0;
            break;
          }
      for (const int a : disk) in_disk[a] = 0;
    }
  }

  std::vector<SymmetricSamplePair> pairs;
  for (const int s : candidates) {
    if (!candidate[s]) continue;
    const int is = index_in_region[s];
    if (grown.image[is] == s) continue;
    const GeodesicTable::Row& row = table_.row(s);
    float disk_stretch = grown.stretch[is];
    for (std::size_t j = 0; j < row.neighbor.size(); ++j)
      if (row.distance[j] <= radius) disk_stretch = std::max(disk_stretch, grown.stretch[index_in_region[row.neighbor[j]]]);
    pairs.push_back({s, grown.image[is], disk_stretch});
    pairs.push_back({grown.image[is], s, disk_stretch});
  }
  std::sort(pairs.begin(), pairs.end(), [](const SymmetricSamplePair& u, const SymmetricSamplePair& v) {
    return u.sample < v.sample || (u.sample == v.sample && u.image < v.image);
  });
  pairs.erase(std::unique(pairs.begin(), pairs.end(),
                          [](const SymmetricSamplePair& u, const SymmetricSamplePair& v) {
                            return u.sample == v.sample && u.image == v.image;
                          }),
              pairs.end());
  return pairs;
}

}  // namespace rsym
