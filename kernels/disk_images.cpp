#include "kernels/disk_images.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace rsym {
namespace {

// A disk centre of one map within r of the query: pair (centre, image) at distance d from it.
struct Centre {
  int map;
  float distance;
  int centre;
  int image;
  bool operator<(const Centre& o) const {
    if (map != o.map) return map < o.map;
    if (distance != o.distance) return distance < o.distance;
    if (centre != o.centre) return centre < o.centre;
    return image < o.image;
  }
};

// d(a, b) from a's row (0 when a == b), or -1 when b is farther than R_t.
float table_distance(const GeodesicTable& table, int a, int b) {
  if (a == b) return 0.0f;
  const int entry = table.find(a, b);
  return entry < 0 ? -1.0f : table.row(a).distance[static_cast<std::size_t>(entry)];
}

// A sample near the predicted image point.
struct Candidate {
  double planar;  // squared distance from the predicted point in f(s*)'s tangent plane
  int sample;
};

// The image of x under the map of `refs` (refs[0] the anchor s*, the centre nearest x, at
// distance d(x, s*) > 0; orientation o of the map), placed as region growing places a point: the
// map's rotation theta from s*'s frame into f(s*)'s is the circular mean over the other
// references c of angle_{f(s*)}(f(c)) - o angle_{s*}(c), and x's polar coordinates at s*,
// (d(x, s*), alpha), predict the point (d(x, s*), o alpha + theta) of f(s*)'s tangent plane.
// Among f(s*) and its row's samples within `slack` of that point in the plane (the nearest of
// them always), the one that best keeps d(y, f(c)) = d(x, c) over the references is the image.
// -1 without a second reference to fix theta or when x is not in s*'s row. `near` is scratch.
int place_image(const GeodesicTable& table, int x, const std::vector<Centre>& refs, int orientation, double slack,
                std::vector<Candidate>& near) {
  const Centre& anchor = refs.front();
  const GeodesicTable::Row& from = table.row(anchor.centre);
  const GeodesicTable::Row& to = table.row(anchor.image);
  std::complex<double> rotation(0, 0);
  for (std::size_t k = 1; k < refs.size(); ++k) {
    const int ec = from.find(refs[k].centre), ei = to.find(refs[k].image);
    if (ec < 0 || ei < 0) continue;
    rotation += std::polar(1.0, static_cast<double>(to.angle[static_cast<std::size_t>(ei)]) -
                                    orientation * static_cast<double>(from.angle[static_cast<std::size_t>(ec)]));
  }
  const int ex = from.find(x);
  if (std::abs(rotation) == 0 || ex < 0) return -1;
  const double rho = anchor.distance;
  const double phi = orientation * static_cast<double>(from.angle[static_cast<std::size_t>(ex)]) + std::arg(rotation);
  // Squared distance in f(s*)'s tangent plane from the predicted point to a sample at (d, a).
  const auto planar = [&](double d, double a) { return d * d + rho * rho - 2 * d * rho * std::cos(a - phi); };
  near.clear();
  near.push_back({rho * rho, anchor.image});
  for (std::size_t e = 0; e < to.size(); ++e)
    if (to.distance[e] <= rho + 2 * slack) near.push_back({planar(to.distance[e], to.angle[e]), to.neighbor[e]});
  double nearest = near.front().planar;
  for (const Candidate& c : near) nearest = std::min(nearest, c.planar);
  const double reach = std::sqrt(nearest) + slack;
  int best = -1;
  double best_score = std::numeric_limits<double>::infinity(), best_planar = 0;
  for (const Candidate& c : near) {
    if (c.planar > reach * reach) continue;
    double score = 0;
    bool measured = true;
    for (const Centre& ref : refs) {
      const float d = table_distance(table, c.sample, ref.image);
      if (d < 0) {
        measured = false;
        break;
      }
      const double residual = static_cast<double>(d) - ref.distance;
      score += residual * residual;
    }
    if (!measured) score = std::numeric_limits<double>::max();  // kept only when nothing is measured
    if (best < 0 || score < best_score || (score == best_score && c.planar < best_planar)) {
      best = c.sample;
      best_score = score;
      best_planar = c.planar;
    }
  }
  return best;
}

}  // namespace

std::vector<std::vector<int>> mapped_disk_images(const GeodesicTable& table, const std::vector<int>& pair_sample,
                                                 const std::vector<int>& pair_image, const std::vector<int>& pair_map,
                                                 const std::vector<int>& map_orientation,
                                                 const std::vector<int>& queries, const DiskImageOptions& options) {
  const int num_samples = table.num_rows();
  if (!(options.radius > 0) || !(2 * options.radius <= table.max_distance() * (1 + 1e-6)))
    throw std::invalid_argument("mapped disk images: the radius must be > 0 and at most half the table radius");
  if (options.max_references < 1) throw std::invalid_argument("mapped disk images: max_references must be >= 1");
  if (pair_image.size() != pair_sample.size() || pair_map.size() != pair_sample.size())
    throw std::invalid_argument("mapped disk images: the pair columns differ in length");
  const auto in_range = [&](int s) { return s >= 0 && s < num_samples; };
  for (std::size_t p = 0; p < pair_sample.size(); ++p) {
    if (!in_range(pair_sample[p]) || !in_range(pair_image[p]))
      throw std::invalid_argument("mapped disk images: pair " + std::to_string(p) + " has a sample out of range");
    if (pair_map[p] < 0 || static_cast<std::size_t>(pair_map[p]) >= map_orientation.size())
      throw std::invalid_argument("mapped disk images: pair " + std::to_string(p) + " names no map");
  }
  for (const int o : map_orientation)
    if (o != 1 && o != -1) throw std::invalid_argument("mapped disk images: a map orientation is not +1 or -1");
  for (const int q : queries)
    if (!in_range(q)) throw std::invalid_argument("mapped disk images: query " + std::to_string(q) + " out of range");

  // The pairs by sample (counting sort: each sample's pairs in file order).
  std::vector<std::size_t> offset(static_cast<std::size_t>(num_samples) + 1, 0);
  for (const int s : pair_sample) ++offset[static_cast<std::size_t>(s) + 1];
  for (int s = 0; s < num_samples; ++s) offset[s + 1] += offset[s];
  std::vector<std::size_t> fill(offset.begin(), offset.end() - 1);
  std::vector<int> by_sample(pair_sample.size());
  for (std::size_t p = 0; p < pair_sample.size(); ++p) by_sample[fill[pair_sample[p]]++] = static_cast<int>(p);

  const float radius = static_cast<float>(options.radius);
  const double slack = 0.5 * options.radius;
  const std::size_t max_refs = static_cast<std::size_t>(options.max_references);
  std::vector<std::vector<int>> images(queries.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, queries.size()), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<Centre> centres, refs, spread;
    std::vector<char> used;
    std::vector<Candidate> near;
    for (std::size_t q = range.begin(); q != range.end(); ++q) {
      const int x = queries[q];
      centres.clear();
      const auto add_centre = [&](int c, float d) {
        for (std::size_t k = offset[c]; k < offset[c + 1]; ++k) {
          const int p = by_sample[k];
          centres.push_back({pair_map[p], d, c, pair_image[p]});
        }
      };
      add_centre(x, 0.0f);
      const GeodesicTable::Row& row = table.row(x);
      for (std::size_t e = 0; e < row.size(); ++e)
        if (row.distance[e] <= radius) add_centre(row.neighbor[e], row.distance[e]);
      std::sort(centres.begin(), centres.end());
      std::vector<int>& out = images[q];
      // Per map: x's own pair images exactly (it is a centre), then up to two images in all
      // (f and f^-1), each anchored at the nearest centre not yet explained by an earlier one.
      for (std::size_t begin = 0; begin < centres.size();) {
        std::size_t end = begin;
        while (end < centres.size() && centres[end].map == centres[begin].map) ++end;
        used.assign(end - begin, 0);
        // Marks the unused centres that lie where the anchor's neighbourhood puts them, into refs.
        const auto explain = [&](std::size_t a) {
          const Centre& anchor = centres[begin + a];
          refs.clear();
          for (std::size_t k = a; k < used.size(); ++k) {
            const Centre& c = centres[begin + k];
            if (used[k]) continue;
            if (k != a) {
              const float dc = table_distance(table, anchor.centre, c.centre);
              const float di = table_distance(table, anchor.image, c.image);
              if (dc < 0 || di < 0 || std::abs(static_cast<double>(di) - dc) > slack) continue;
            }
            used[k] = 1;
            refs.push_back(c);
          }
        };
        int placed = 0;
        for (std::size_t k = 0; k < used.size(); ++k) {
          if (centres[begin + k].centre != x) continue;
          out.push_back(centres[begin + k].image);
          if (used[k]) continue;
          explain(k);
          ++placed;
        }
        for (; placed < 2; ++placed) {
          std::size_t a = 0;
          while (a < used.size() && used[a]) ++a;
          if (a == used.size()) break;
          explain(a);
          // x in a single disk of the map: the map's other centres around s* (within r of it and
          // where its neighbourhood puts them) fix its rotation there.
          if (refs.size() < 2) {
            const Centre anchor = refs.front();
            const GeodesicTable::Row& around = table.row(anchor.centre);
            for (std::size_t e = 0; e < around.size() && refs.size() < max_refs; ++e) {
              if (around.distance[e] > radius) continue;
              const int c = around.neighbor[e];
              const float dx = table_distance(table, x, c);
              if (dx < 0) continue;
              for (std::size_t k = offset[c]; k < offset[c + 1] && refs.size() < max_refs; ++k) {
                const int p = by_sample[k];
                if (pair_map[p] != anchor.map) continue;
                const float di = table_distance(table, anchor.image, pair_image[p]);
                if (di < 0 || std::abs(static_cast<double>(di) - around.distance[e]) > slack) continue;
                refs.push_back({anchor.map, dx, c, pair_image[p]});
              }
            }
          }
          // At most max_refs references, evenly over their ranks by distance from x (the anchor
          // first).
          if (refs.size() > max_refs) {
            spread.clear();
            for (std::size_t k = 0; k < max_refs; ++k)
              spread.push_back(refs[max_refs == 1 ? 0 : k * (refs.size() - 1) / (max_refs - 1)]);
            refs.swap(spread);
          }
          const int y = place_image(table, x, refs, map_orientation[static_cast<std::size_t>(centres[begin].map)],
                                    0.5 * slack, near);
          if (y >= 0) out.push_back(y);
        }
        begin = end;
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
    }
  });
  return images;
}

}  // namespace rsym
