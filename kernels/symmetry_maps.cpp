#include "kernels/symmetry_maps.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <limits>
#include <string>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "kernels/farthest_point_order.h"
#include "kernels/local_geodesics.h"

namespace rsym {
namespace {

// A partial map or its inverse, as (domain sample, image sample) entries.
struct DirectedMap {
  int map = 0;
  int direction = 1;
  int orientation = 1;
  std::vector<int> domain, image;
};

bool images_agree(const GeodesicTable& table, int a, int b, double tolerance) {
  if (a == b) return true;
  const GeodesicTable::Row& row = table.row(a);
  const int entry = row.find(b);
  return entry >= 0 && row.distance[static_cast<std::size_t>(entry)] <= tolerance;
}

}  // namespace

bool dense_maps_agree(const GeodesicTable& table, const std::vector<int>& a, const std::vector<int>& b,
                      const SymmetryMapOptions& options) {
  if (a.size() != b.size()) throw std::invalid_argument("dense_maps_agree: the maps have different sample counts");
  std::vector<int> shared;
  for (std::size_t x = 0; x < a.size(); ++x)
    if (a[x] >= 0 && b[x] >= 0) shared.push_back(static_cast<int>(x));
  const std::size_t checks = std::min<std::size_t>(shared.size(), static_cast<std::size_t>(std::max(1, options.max_checks)));
  if (static_cast<int>(checks) < options.min_overlap) return false;
  std::size_t agreeing = 0;
  for (std::size_t k = 0; k < checks; ++k) {
    const std::size_t x = static_cast<std::size_t>(shared[k * shared.size() / checks]);
    agreeing += images_agree(table, a[x], b[x], options.agreement_distance);
  }
  return agreeing >= options.min_agreement * static_cast<double>(checks);
}

bool symmetry_map_listed(const GeodesicTable& table, const SymmetryMap& map, const std::vector<SymmetryMap>& listed,
                         const SymmetryMapOptions& options) {
  for (const SymmetryMap& other : listed)
    if (other.orientation == map.orientation && dense_maps_agree(table, map.image, other.image, options)) return true;
  return false;
}

std::vector<SymmetryMap> compose_symmetry_maps(const GeodesicTable& table, const std::vector<SymmetryMap>& maps,
                                               const SymmetryMapOptions& options, int max_new) {
  const std::size_t num_samples = static_cast<std::size_t>(table.num_rows());
  for (const SymmetryMap& map : maps)
    if (map.image.size() != num_samples)
      throw std::invalid_argument("compose_symmetry_maps: a map's image does not have one entry per sample");
  std::vector<int> identity(num_samples);
  for (std::size_t x = 0; x < num_samples; ++x) identity[x] = static_cast<int>(x);
  std::vector<SymmetryMap> listed = maps, added;
  const double min_domain = options.min_domain_fraction * static_cast<double>(num_samples);
  std::size_t pairs_done = 0;  // the rows of `listed` whose pairs with every earlier map are composed
  while (static_cast<int>(added.size()) < max_new) {
    const std::size_t count = listed.size();
    bool grew = false;
    for (std::size_t i = 0; i < count && static_cast<int>(added.size()) < max_new; ++i)
      for (std::size_t j = 0; j < count && static_cast<int>(added.size()) < max_new; ++j) {
        if (i < pairs_done && j < pairs_done) continue;  // composed in an earlier round
        const SymmetryMap& f = listed[i];
        const SymmetryMap& g = listed[j];
        SymmetryMap h;
        h.orientation = f.orientation * g.orientation;
        h.image.assign(num_samples, -1);
        for (std::size_t x = 0; x < num_samples; ++x) {
          const int gx = g.image[x];
          if (gx < 0) continue;
          h.image[x] = f.image[static_cast<std::size_t>(gx)];
          h.domain_size += h.image[x] >= 0;
        }
        if (h.domain_size < min_domain || (h.orientation == 1 && dense_maps_agree(table, h.image, identity, options))) continue;
        if (symmetry_map_listed(table, h, listed, options)) continue;
        h.members = f.members;
        h.members.insert(h.members.end(), g.members.begin(), g.members.end());
        listed.push_back(h);
        added.push_back(std::move(h));
        grew = true;
      }
    pairs_done = count;
    if (!grew) break;
  }
  return added;
}

std::vector<SymmetryMap> assemble_symmetry_maps(const GeodesicTable& table, const std::vector<PartialMapView>& maps,
                                                const SymmetryMapOptions& options) {
  if (!(options.agreement_distance > 0) || !std::isfinite(options.agreement_distance))
    throw std::invalid_argument("assemble_symmetry_maps: agreement_distance must be > 0");
  if (!(options.min_agreement > 0 && options.min_agreement <= 1))
    throw std::invalid_argument("assemble_symmetry_maps: min_agreement must be in (0, 1]");
  if (options.max_checks < 1) throw std::invalid_argument("assemble_symmetry_maps: max_checks must be >= 1");
  if (options.min_overlap < 1) throw std::invalid_argument("assemble_symmetry_maps: min_overlap must be >= 1");
  if (!(options.min_domain_fraction >= 0 && options.min_domain_fraction <= 1))
    throw std::invalid_argument("assemble_symmetry_maps: min_domain_fraction must be in [0, 1]");
  const int num_samples = table.num_rows();

  // Every map forward and inverted. The inverse keeps, for an image sample reached from
  // several region samples (a fold within epsilon), the one nearest the seed (region order).
  std::vector<DirectedMap> directed;
  std::vector<int> inverse_of(static_cast<std::size_t>(num_samples), -1);
  for (std::size_t m = 0; m < maps.size(); ++m) {
    const PartialMapView& view = maps[m];
    if (!view.region || !view.image || view.region->size() != view.image->size())
      throw std::invalid_argument("assemble_symmetry_maps: map " + std::to_string(m) +
                                  ": region and image differ in size");
    DirectedMap forward{static_cast<int>(m), 1, view.orientation, {}, {}};
    DirectedMap inverse{static_cast<int>(m), -1, view.orientation, {}, {}};
    for (std::size_t i = 0; i < view.region->size(); ++i) {
      const int x = (*view.region)[i], y = (*view.image)[i];
      if (x < 0 || x >= num_samples || y < 0 || y >= num_samples)
        throw std::invalid_argument("assemble_symmetry_maps: map " + std::to_string(m) + ": sample out of range");
      forward.domain.push_back(x);
      forward.image.push_back(y);
      if (inverse_of[static_cast<std::size_t>(y)] < 0) {
        inverse_of[static_cast<std::size_t>(y)] = x;
        inverse.domain.push_back(y);
        inverse.image.push_back(x);
      }
    }
    for (int y : inverse.domain) inverse_of[static_cast<std::size_t>(y)] = -1;
    directed.push_back(std::move(forward));
    directed.push_back(std::move(inverse));
  }
  std::vector<int> order(directed.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return directed[static_cast<std::size_t>(a)].domain.size() > directed[static_cast<std::size_t>(b)].domain.size();
  });

  std::vector<SymmetryMap> assembled;
  std::vector<std::vector<int>> owners(static_cast<std::size_t>(num_samples));  // assembled maps imaging x
  std::vector<int> overlap, agree, touched;
  for (int d : order) {
    const DirectedMap& map = directed[static_cast<std::size_t>(d)];
    if (map.domain.empty()) continue;
    overlap.resize(assembled.size(), 0);
    agree.resize(assembled.size(), 0);
    // Agreement is measured on up to max_checks samples spread evenly over the domain (in
    // growth order, so from the seed outward): the join decision needs fractions, not counts.
    const std::size_t n = map.domain.size();
    const std::size_t checks = std::min<std::size_t>(n, static_cast<std::size_t>(options.max_checks));
    for (std::size_t k = 0; k < checks; ++k) {
      const std::size_t i = k * n / checks;
      const int x = map.domain[i];
      for (int c : owners[static_cast<std::size_t>(x)]) {
        const SymmetryMap& candidate = assembled[static_cast<std::size_t>(c)];
        if (candidate.orientation != map.orientation) continue;
        if (overlap[static_cast<std::size_t>(c)]++ == 0) touched.push_back(c);
        if (images_agree(table, candidate.image[static_cast<std::size_t>(x)], map.image[i], options.agreement_distance))
          ++agree[static_cast<std::size_t>(c)];
      }
    }
    int best = -1;
    std::sort(touched.begin(), touched.end());
    for (int c : touched) {
      const int shared = overlap[static_cast<std::size_t>(c)], agreeing = agree[static_cast<std::size_t>(c)];
      if (shared >= options.min_overlap && agreeing >= options.min_agreement * shared &&
          (best < 0 || agreeing > agree[static_cast<std::size_t>(best)]))
        best = c;
    }
    for (int c : touched) overlap[static_cast<std::size_t>(c)] = agree[static_cast<std::size_t>(c)] = 0;
    touched.clear();
    if (best < 0) {
      best = static_cast<int>(assembled.size());
      SymmetryMap fresh;
      fresh.orientation = map.orientation;
      fresh.image.assign(static_cast<std::size_t>(num_samples), -1);
      assembled.push_back(std::move(fresh));
    }
    SymmetryMap& target = assembled[static_cast<std::size_t>(best)];
    target.members.push_back({map.map, map.direction});
    for (std::size_t i = 0; i < map.domain.size(); ++i) {
      const int x = map.domain[i];
      if (target.image[static_cast<std::size_t>(x)] >= 0) continue;
      target.image[static_cast<std::size_t>(x)] = map.image[i];
      owners[static_cast<std::size_t>(x)].push_back(best);
      ++target.domain_size;
    }
  }

  std::vector<SymmetryMap> reported;
  for (SymmetryMap& map : assembled)
    if (map.domain_size > 0 && map.domain_size >= options.min_domain_fraction * num_samples)
      reported.push_back(std::move(map));
  std::stable_sort(reported.begin(), reported.end(),
                   [](const SymmetryMap& a, const SymmetryMap& b) { return a.domain_size > b.domain_size; });
  return reported;
}

bool partial_map_agrees(const GeodesicTable& table, const PartialMapView& map, const std::vector<int>& image,
                        const SymmetryMapOptions& options) {
  if (!map.region || !map.image || map.region->size() != map.image->size())
    throw std::invalid_argument("partial_map_agrees: region and image differ in size");
  const std::size_t n = map.region->size();
  const std::size_t checks = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, options.max_checks)));
  int shared_forward = 0, agree_forward = 0, shared_inverse = 0, agree_inverse = 0;
  for (std::size_t k = 0; k < checks; ++k) {
    const std::size_t i = k * n / checks;
    const int x = (*map.region)[i], y = (*map.image)[i];
    if (x < 0 || y < 0 || x >= static_cast<int>(image.size()) || y >= static_cast<int>(image.size()))
      throw std::invalid_argument("partial_map_agrees: sample out of range");
    if (image[static_cast<std::size_t>(x)] >= 0) {
      ++shared_forward;
      agree_forward += images_agree(table, image[static_cast<std::size_t>(x)], y, options.agreement_distance);
    }
    if (image[static_cast<std::size_t>(y)] >= 0) {
      ++shared_inverse;
      agree_inverse += images_agree(table, image[static_cast<std::size_t>(y)], x, options.agreement_distance);
    }
  }
  const auto agrees = [&](int shared, int agreeing) {
    return shared >= options.min_overlap && agreeing >= options.min_agreement * shared;
  };
  return agrees(shared_forward, agree_forward) || agrees(shared_inverse, agree_inverse);
}

void measure_symmetry_map_distortion(const HalfedgeMesh& mesh, const std::vector<int>& sample_vertex,
                                     std::vector<SymmetryMap>& maps, const SymmetryMapOptions& options) {
  if (options.distortion_landmarks < 1)
    throw std::invalid_argument("measure_symmetry_map_distortion: distortion_landmarks must be >= 1");
  if (!(options.max_distortion >= 0) || !std::isfinite(options.max_distortion))
    throw std::invalid_argument("measure_symmetry_map_distortion: max_distortion must be finite and >= 0");
  if (maps.empty() || sample_vertex.empty()) return;
  const int num_samples = static_cast<int>(sample_vertex.size());
  const double unlimited = std::numeric_limits<double>::infinity();
  for (const SymmetryMap& map : maps)
    if (static_cast<int>(map.image.size()) != num_samples)
      throw std::invalid_argument("measure_symmetry_map_distortion: a map's image is not one entry per sample");

  // A farthest-point order over the samples, from sample 0, long enough that every map with a
  // domain of more than half the surface holds several of its first entries.
  const FarthestPointOrder landmarks =
      farthest_point_order(mesh, sample_vertex, std::min(num_samples, 4 * options.distortion_landmarks + 4));
  const std::vector<int>& order = landmarks.order;
  const std::vector<std::vector<double>>& from_order = landmarks.distance;

  tbb::enumerable_thread_specific<LocalGeodesicSolver> solvers([&mesh] { return LocalGeodesicSolver(mesh); });
  tbb::parallel_for(std::size_t(0), maps.size(), [&](std::size_t m) {
    SymmetryMap& map = maps[m];
    LocalGeodesicSolver& local = solvers.local();
    std::vector<double> stretch;
    int landmarks = 0;
    for (std::size_t k = 0; k < order.size() && landmarks < options.distortion_landmarks; ++k) {
      const int l = order[k];
      const int fl = map.image[static_cast<std::size_t>(l)];
      if (fl < 0) continue;
      ++landmarks;
      local.solve(sample_vertex[static_cast<std::size_t>(fl)], unlimited);
      for (int y = 0; y < num_samples; ++y) {
        const int fy = map.image[static_cast<std::size_t>(y)];
        if (fy < 0) {  // outside the domain: as far from an isometry of the whole surface as can be
          stretch.push_back(unlimited);
          continue;
        }
        const double d_source = from_order[k][static_cast<std::size_t>(y)];
        const double d_image = local.distance(sample_vertex[static_cast<std::size_t>(fy)]);
        stretch.push_back(std::isfinite(d_source) && std::isfinite(d_image) ? std::abs(d_source - d_image) : unlimited);
      }
    }
    if (stretch.empty()) {
      map.distortion = unlimited;
      return;
    }
    std::nth_element(stretch.begin(), stretch.begin() + stretch.size() / 2, stretch.end());
    map.distortion = stretch[stretch.size() / 2];
  });
  if (options.max_distortion > 0)
    maps.erase(std::remove_if(maps.begin(), maps.end(),
                              [&](const SymmetryMap& map) { return !(map.distortion <= options.max_distortion); }),
               maps.end());
  std::stable_sort(maps.begin(), maps.end(),
                   [](const SymmetryMap& a, const SymmetryMap& b) { return a.distortion < b.distortion; });
}

}  // namespace rsym
