// Point and direction pruning of discrete symmetry candidates; see discrete_candidates.h.
#include "kernels/discrete_candidates.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "kernels/angles.h"
#include "kernels/errors.h"
#include "kernels/geodesic_ring_profile.h"

namespace rsym {

namespace {

// |a - b| on the circle, in [0, pi].
double angle_gap(double a, double b) {
  const double d = std::fabs(wrap_angle_below_two_pi(a - b));
  return std::min(d, kTwoPi - d);
}

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Everything direction pruning needs about one candidate's r-disk.
struct Descriptor {
  bool valid = false;
  Eigen::VectorXd wks;  // WKS at the centre over all energies (point pruning)
  // Direction points: patch mesh vertices at distance in [min_direction_radius r, r].
  std::vector<float> distance;  // d(centre, x)
  std::vector<float> angle;     // direction at the centre toward x (centre's tangent frame)
  // Row-major: the alignment score reads whole rows (one point's WKM over the energies).
  RowMatrixXf wkm;              // one row per point: WKM_e(centre, x), every stride-th energy
  RowMatrixXf smooth;           // the same, interpolated at the point itself (interpolate_wkm)
  Eigen::VectorXf wkm_norm;     // row norms
  int max_point = -1;           // argmax of the band-summed WKM (Eq. 12), -1 if no point
  // Log-map coordinates (d cos theta, d sin theta) of the points, bucketed in a grid of cell
  // `cell` over [-r, r]^2 for nearest-point look-ups, and the subset used by the alignment score.
  std::vector<float> px, py;
  double cell = 0;
  int grid = 0;
  std::vector<int> cell_start, cell_point;
  std::vector<int> profile_points;
};

int grid_coordinate(double v, double r, double cell, int grid) {
  return std::clamp(static_cast<int>(std::floor((v + r) / cell)), 0, grid - 1);
}

void build_grid(Descriptor& d, double r, double cell, int max_profile_points) {
  const int n = static_cast<int>(d.distance.size());
  d.cell = cell;
  d.grid = std::max(1, static_cast<int>(std::ceil(2 * r / cell)));
  d.px.resize(n);
  d.py.resize(n);
  std::vector<int> key(n);
  for (int i = 0; i < n; ++i) {
    d.px[i] = static_cast<float>(d.distance[i] * std::cos(d.angle[i]));
    d.py[i] = static_cast<float>(d.distance[i] * std::sin(d.angle[i]));
    key[i] = grid_coordinate(d.py[i], r, cell, d.grid) * d.grid + grid_coordinate(d.px[i], r, cell, d.grid);
  }
  d.cell_start.assign(static_cast<std::size_t>(d.grid) * d.grid + 1, 0);
  for (int i = 0; i < n; ++i) ++d.cell_start[key[i] + 1];
  for (std::size_t c = 1; c < d.cell_start.size(); ++c) d.cell_start[c] += d.cell_start[c - 1];
  d.cell_point.resize(n);
  std::vector<int> fill(d.cell_start.begin(), d.cell_start.end() - 1);
  for (int i = 0; i < n; ++i) d.cell_point[fill[key[i]]++] = i;
  const int step = std::max(1, (n + max_profile_points - 1) / std::max(1, max_profile_points));
  for (int i = 0; i < n; i += step) d.profile_points.push_back(i);
}

// The WKM of t at the log-map point (x, y), interpolated from t's points within one cell
// (weights (1 - d^2 / cell^2)^2; the coarse meshes have r / h ~ 4, where the nearest point
// alone is off by up to h / 2 and the radial profile of the WKM changes by ~10 % over h).
// Returns false if no point lies within one cell.
bool interpolate_wkm(const Descriptor& d, double x, double y, double r, Eigen::VectorXf& out) {
  const int cx = grid_coordinate(x, r, d.cell, d.grid), cy = grid_coordinate(y, r, d.cell, d.grid);
  const double c2 = d.cell * d.cell;
  const int columns = static_cast<int>(d.wkm.cols());
  float* value = out.data();
  std::fill(value, value + columns, 0.0f);
  double total = 0;
  for (int gy = std::max(0, cy - 1); gy <= std::min(d.grid - 1, cy + 1); ++gy)
    for (int gx = std::max(0, cx - 1); gx <= std::min(d.grid - 1, cx + 1); ++gx) {
      const int c = gy * d.grid + gx;
      for (int k = d.cell_start[c]; k < d.cell_start[c + 1]; ++k) {
        const int i = d.cell_point[k];
        const double d2 = (d.px[i] - x) * (d.px[i] - x) + (d.py[i] - y) * (d.py[i] - y);
        if (d2 >= c2) continue;
        const double u = 1 - d2 / c2, w = u * u;
        const float weight = static_cast<float>(w);
        const float* row = d.wkm.data() + static_cast<std::ptrdiff_t>(i) * columns;  // row-major
        for (int e = 0; e < columns; ++e) value[e] += weight * row[e];
        total += w;
      }
    }
  if (total <= 0) return false;
  const float scale = static_cast<float>(total);
  for (int e = 0; e < columns; ++e) value[e] /= scale;
  return true;
}

// Disk-wide WKM mismatch of the alignment (orientation, angle): every profile point x of s is
// carried to the log-map point (d_x, orientation * theta_x + angle) of t and compared with the
// WKM of t interpolated there:
//     E = sqrt( sum_x ||W_s(x) - W_t(y(x))||^2 / sum_x (||W_s(x)||^2 + ||W_t(y(x))||^2) ),
// in [0, 1] (1 if fewer than half of the points find a partner).
double alignment_mismatch(const Descriptor& s, const Descriptor& t, int orientation, double angle, double r,
                          Eigen::VectorXf& buffer) {
  double num = 0, den = 0;
  int matched = 0;
  buffer.resize(t.wkm.cols());
  // (d, theta) -> (d, o theta + a) as a rotation of (px, o py): one sincos per score.
  const double ca = std::cos(angle), sa = std::sin(angle);
  for (int x : s.profile_points) {
    const double px = s.px[x], py = orientation * static_cast<double>(s.py[x]);
    if (!interpolate_wkm(t, px * ca - py * sa, px * sa + py * ca, r, buffer)) continue;
    ++matched;
    num += (s.smooth.row(x).transpose() - buffer).squaredNorm();
    den += static_cast<double>(s.smooth.row(x).squaredNorm()) + static_cast<double>(buffer.squaredNorm());
  }
  if (2 * matched < static_cast<int>(s.profile_points.size()) || den <= 0) return 1.0;
  return std::sqrt(num / den);
}

bool interpolate_wkm(const Descriptor& d, double x, double y, double r, Eigen::VectorXf& out);

void compute_descriptor(const HalfedgeMesh& mesh, LocalGeodesicSolver& solver, int vertex,
                        const WaveKernelEnergies& energies, const DiscreteCandidatesOptions& options,
                        Descriptor& out) {
  const double r = options.radius;
  solver.solve(vertex, r + mesh.mean_edge_length());
  const GeodesicPatch patch = extract_geodesic_patch(mesh, solver, r);
  if (patch.mesh.num_faces() == 0) return;
  LaplaceSpectrumOptions spectrum_options;
  spectrum_options.max_eigenvalue = energies.max_eigenvalue;
  LaplaceSpectrum spectrum;
  try {
    spectrum = laplace_spectrum(patch.mesh, spectrum_options);
  } catch (const InvalidInputException&) {
    return;
  } catch (const SolverException&) {
    return;
  }
  const Eigen::MatrixXd map = wave_kernel_map(spectrum, patch.center, energies);  // n x M
  out.wks = map.row(patch.center).transpose();

  const int num_energies = static_cast<int>(map.cols());
  const int stride = std::max(1, options.energy_stride);
  const int columns = (num_energies + stride - 1) / stride;
  const double min_d = options.min_direction_radius * r;
  std::vector<int> points;
  for (int p = 0; p < patch.num_mesh_vertices; ++p) {
    if (p == patch.center) continue;
    const double d = solver.distance(patch.mesh_vertex[p]);
    if (d >= min_d && d <= r) points.push_back(p);
  }
  const int n = static_cast<int>(points.size());
  out.distance.resize(n);
  out.angle.resize(n);
  out.wkm.resize(n, columns);
  out.wkm_norm.resize(n);
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const int p = points[i];
    const int v = patch.mesh_vertex[p];
    out.distance[i] = static_cast<float>(solver.distance(v));
    out.angle[i] = static_cast<float>(solver.source_angle(v));
    for (int c = 0; c < columns; ++c) out.wkm(i, c) = static_cast<float>(map(p, c * stride));
    out.wkm_norm[i] = out.wkm.row(i).norm();
    const double scalar = map.row(p).sum();  // band-summed WKM, the scalar of Eq. 12
    if (scalar > best) {  // strict: the first (lowest patch index) of equal maxima
      best = scalar;
      out.max_point = i;
    }
  }
  build_grid(out, r, std::max(mesh.mean_edge_length(), 0.125 * r), options.max_alignment_points);
  // Both sides of the alignment score use the same interpolation (no blur bias).
  out.smooth.resize(n, columns);
  Eigen::VectorXf value(columns);
  for (int i = 0; i < n; ++i) {
    interpolate_wkm(out, out.px[i], out.py[i], r, value);
    out.smooth.row(i) = value.transpose();
  }
  out.valid = true;
}

double relative_distance(const RowMatrixXf& a, int ia, float na, const RowMatrixXf& b, int ib,
                         float nb) {
  const float denom = na + nb;
  if (denom <= 0) return 0;
  return static_cast<double>((a.row(ia) - b.row(ib)).norm() / denom);
}

// Is sample k listed in `row` with distance < limit (limit <= 0: listed at all)?
bool listed_closer(const GeodesicTable::Row& row, int k, double limit) {
  const int entry = row.find(k);
  if (entry < 0) return false;
  if (limit <= 0) return true;
  return row.distance[entry] < limit;
}

struct AngleCandidate {
  double angle;
  double mismatch;
};

}  // namespace

DiscreteCandidates find_discrete_candidates(const HalfedgeMesh& mesh, const std::vector<int>& sample_vertex,
                                            const GeodesicTable& rows,
                                            const std::vector<int>& candidate_samples,
                                            const DiscreteCandidatesOptions& options,
                                            const std::vector<int>& target_samples,
                                            DiscreteCandidatesProgress* progress) {
  if (!(options.radius > 0)) throw InvalidInputException("find_discrete_candidates: radius must be > 0");
  if (options.best_matches_per_sample < 1 || options.max_directions_per_pair < 1)
    throw InvalidInputException("find_discrete_candidates: best_matches_per_sample and max_directions_per_pair must be >= 1");
  if (!(options.max_descriptor_distance >= 0) || !(options.direction_tolerance >= 0) ||
      !(options.match_separation >= 0) || !(options.min_pair_distance >= 0) ||
      !(options.direction_distance_tolerance >= 0) || !(options.angle_cluster_tolerance >= 0) ||
      !(options.min_direction_radius >= 0 && options.min_direction_radius < 1) ||
      !(options.context_radius >= 0) || (options.context_radius > 0 && options.context_rings < 1))
    throw InvalidInputException("find_discrete_candidates: invalid threshold");
  if (static_cast<std::size_t>(rows.num_rows()) != sample_vertex.size())
    throw InvalidInputException("find_discrete_candidates: one geodesic row per sample required");
  for (const std::vector<int>* list : {&candidate_samples, &target_samples})
    for (int s : *list)
      if (s < 0 || s >= static_cast<int>(sample_vertex.size()))
        throw InvalidInputException("find_discrete_candidates: candidate or target sample out of range");
  for (int v : sample_vertex)
    if (v < 0 || v >= mesh.num_vertices())
      throw InvalidInputException("find_discrete_candidates: sample vertex out of range");

  DiscreteCandidates result;
  result.candidate_samples = candidate_samples;
  if (candidate_samples.empty()) return result;
  const double r = options.radius;
  const double h = mesh.mean_edge_length();
  const WaveKernelEnergies energies = wave_kernel_energies(r, h, options.wave_kernel);

  // Every sample with a descriptor: the sources (candidate_samples) and the targets, in one
  // list (`described`, sorted, unique); source i is described[source_index[i]], target j is
  // described[target_index[j]].
  std::vector<int> described = candidate_samples;
  described.insert(described.end(), target_samples.begin(), target_samples.end());
  std::sort(described.begin(), described.end());
  described.erase(std::unique(described.begin(), described.end()), described.end());
  auto index_in_described = [&](const std::vector<int>& list) {
    std::vector<int> index(list.size());
    for (std::size_t i = 0; i < list.size(); ++i)
      index[i] = static_cast<int>(std::lower_bound(described.begin(), described.end(), list[i]) - described.begin());
    return index;
  };
  const std::vector<int> source_index = index_in_described(candidate_samples);
  const std::vector<int> target_index = index_in_described(target_samples.empty() ? candidate_samples : target_samples);
  const int n = static_cast<int>(candidate_samples.size());
  const int num_targets = static_cast<int>(target_index.size());
  const int num_described = static_cast<int>(described.size());
  result.target_samples = num_targets;
  const auto begin_step = [progress](int step, long long total) {
    if (!progress) return;
    progress->done = 0;
    progress->total = total;
    progress->step = step;
  };
  const auto add_done = [progress](long long work) {
    if (progress) progress->done += work;
  };

  // 1. Local descriptors, one r-disk per source or target.
  std::vector<Descriptor> descriptors(num_described);
  begin_step(1, num_described);
  {
    tbb::enumerable_thread_specific<LocalGeodesicSolver> solvers([&mesh] { return LocalGeodesicSolver(mesh); });
    tbb::parallel_for(tbb::blocked_range<int>(0, num_described, 4), [&](const tbb::blocked_range<int>& range) {
      LocalGeodesicSolver& solver = solvers.local();
      for (int i = range.begin(); i < range.end(); ++i)
        compute_descriptor(mesh, solver, sample_vertex[described[i]], energies, options, descriptors[i]);
      add_done(range.size());
    });
  }
  for (int i : source_index) result.candidates_without_descriptor += descriptors[i].valid ? 0 : 1;

  // 2. Point pruning: per source, distances to every target farther than 2 r, the k best
  //    within tau after non-maximum suppression.
  struct SourceStats {
    long long considered = 0, within_tau = 0;
  };
  std::vector<std::vector<std::pair<int, double>>> kept(n);  // index into described, distance
  std::vector<SourceStats> stats(n);
  const double separation = options.match_separation * r;
  begin_step(2, n);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 8), [&](const tbb::blocked_range<int>& range) {
    std::vector<std::pair<double, int>> matches;
    for (int i = range.begin(); i < range.end(); ++i) {
      const int s = candidate_samples[i];
      const Descriptor& source = descriptors[source_index[i]];
      const GeodesicTable::Row& row = rows.row(s);
      matches.clear();
      for (int j = 0; j < num_targets; ++j) {
        const int t = described[target_index[j]];
        if (t == s || listed_closer(row, t, options.min_pair_distance)) continue;
        ++stats[i].considered;
        const Descriptor& target = descriptors[target_index[j]];
        if (!source.valid || !target.valid) continue;
        const double d = wave_kernel_signature_distance(source.wks, target.wks);
        if (d <= options.max_descriptor_distance) matches.emplace_back(d, target_index[j]);
      }
      stats[i].within_tau = static_cast<long long>(matches.size());
      std::sort(matches.begin(), matches.end());
      for (const auto& m : matches) {
        if (static_cast<int>(kept[i].size()) >= options.best_matches_per_sample) break;
        const int t = described[m.second];
        bool suppressed = false;
        if (separation > 0)
          for (const auto& k : kept[i])
            if (described[k.first] == t || listed_closer(rows.row(t), described[k.first], separation)) {
              suppressed = true;
              break;
            }
        if (!suppressed) kept[i].emplace_back(m.second, m.first);
      }
    }
    add_done(range.size());
  });
  // Symmetric closure: (s, t) is kept if s kept t or t kept s (a true symmetry pairs both
  // ways, and the region growing from either end finds it; keeping both orders lets the
  // growing start at either end, which matters for partial maps whose disks are clipped).
  std::vector<std::pair<std::pair<int, int>, double>> ordered;  // ((i, j), distance)
  for (int i = 0; i < n; ++i) {
    result.pairs_considered += stats[i].considered;
    result.pairs_within_tau += stats[i].within_tau;
    result.pairs_best_k += static_cast<long long>(kept[i].size());
    for (const auto& k : kept[i]) {
      ordered.push_back({{source_index[i], k.first}, k.second});
      ordered.push_back({{k.first, source_index[i]}, k.second});
    }
  }
  auto by_samples = [&](const std::pair<std::pair<int, int>, double>& a, const std::pair<std::pair<int, int>, double>& b) {
    const int as = described[a.first.first], bs = described[b.first.first];
    if (as != bs) return as < bs;
    return described[a.first.second] < described[b.first.second];
  };
  std::sort(ordered.begin(), ordered.end(), by_samples);
  ordered.erase(std::unique(ordered.begin(), ordered.end(),
                            [&](const auto& a, const auto& b) { return !by_samples(a, b) && !by_samples(b, a); }),
                ordered.end());
  // (Duplicate candidate samples in the input would give equal (s, t) from different i; the
  // unique above keeps one.)
  result.pairs_after_descriptor.reserve(ordered.size());
  for (const auto& o : ordered)
    result.pairs_after_descriptor.push_back(
        {described[o.first.first], described[o.first.second], o.second});
  // The context of each kept pair: its two samples' geodesic ring profiles, compared.
  if (options.context_radius > 0) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, result.pairs_after_descriptor.size(), 64),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t p = range.begin(); p < range.end(); ++p) {
                          CandidatePair& pair = result.pairs_after_descriptor[p];
                          pair.context_distance = ring_profile_distance(
                              geodesic_ring_profile(rows.row(pair.source), options.context_radius, options.context_rings),
                              geodesic_ring_profile(rows.row(pair.target), options.context_radius, options.context_rings));
                        }
                      });
  }

  // 3. Direction pruning (Eq. 12-13) per kept pair, then alignment scoring and refinement.
  const int num_pairs = static_cast<int>(ordered.size());
  std::vector<std::vector<RegionGrowingSeed>> pair_seeds(num_pairs);
  std::vector<long long> pair_directions(num_pairs, 0), pair_clusters(num_pairs, 0);
  const double distance_window = options.direction_distance_tolerance * h;
  const double sweep_step = options.alignment_sweep_step;
  const int sweep_count = sweep_step > 0 ? std::max(1, static_cast<int>(std::ceil(kTwoPi / sweep_step - 1e-9))) : 0;
  const double final_step = 0.5 * kPi / 180.0;
  begin_step(3, num_pairs);
  tbb::parallel_for(tbb::blocked_range<int>(0, num_pairs, 4), [&](const tbb::blocked_range<int>& range) {
    std::vector<std::pair<double, double>> directions;  // (theta_s, theta_t) per direction pair
    std::vector<double> mismatches;
    std::vector<AngleCandidate> angles, starts, minima;
    std::vector<double> sweep;
    Eigen::VectorXf buffer;
    for (int p = range.begin(); p < range.end(); ++p) {
      const Descriptor& ds = descriptors[ordered[p].first.first];
      const Descriptor& dt = descriptors[ordered[p].first.second];
      directions.clear();
      mismatches.clear();
      // Eq. 13: dir_s pairs s_max with every point of t's disk at the same distance whose WKM
      // vector matches within tau_d; dir_t likewise with t_max.
      auto collect = [&](const Descriptor& a, const Descriptor& b, bool a_is_source) {
        if (a.max_point < 0) return;
        const int x = a.max_point;
        for (int y = 0; y < static_cast<int>(b.distance.size()); ++y) {
          if (std::fabs(b.distance[y] - a.distance[x]) > distance_window) continue;
          const double m = relative_distance(a.wkm, x, a.wkm_norm[x], b.wkm, y, b.wkm_norm[y]);
          if (m > options.direction_tolerance) continue;
          if (a_is_source)
            directions.emplace_back(a.angle[x], b.angle[y]);
          else
            directions.emplace_back(b.angle[y], a.angle[x]);
          mismatches.push_back(m);
        }
      };
      collect(ds, dt, true);
      collect(dt, ds, false);
      pair_directions[p] = static_cast<long long>(directions.size());
      for (int orientation : {+1, -1}) {
        auto score = [&](double a) { return alignment_mismatch(ds, dt, orientation, a, r, buffer); };
        starts.clear();
        // Start angles from Eq. 13: one per cluster of direction-pair angles (best first).
        angles.clear();
        for (std::size_t k = 0; k < directions.size(); ++k)
          angles.push_back({wrap_angle_below_two_pi(directions[k].second - orientation * directions[k].first), mismatches[k]});
        std::sort(angles.begin(), angles.end(), [](const AngleCandidate& a, const AngleCandidate& b) {
          return a.mismatch != b.mismatch ? a.mismatch < b.mismatch : a.angle < b.angle;
        });
        for (const AngleCandidate& a : angles) {
          bool near = false;
          for (const AngleCandidate& st : starts) near = near || angle_gap(st.angle, a.angle) <= options.angle_cluster_tolerance;
          if (!near) starts.push_back({a.angle, 0.0});
        }
        // Start angles from the sweep: its local minima (circular).
        if (sweep_count > 0) {
          sweep.resize(sweep_count);
          for (int k = 0; k < sweep_count; ++k) sweep[k] = score(k * kTwoPi / sweep_count);
          for (int k = 0; k < sweep_count; ++k) {
            const double prev = sweep[(k + sweep_count - 1) % sweep_count], next = sweep[(k + 1) % sweep_count];
            if (sweep[k] <= prev && sweep[k] < next) starts.push_back({k * kTwoPi / sweep_count, 0.0});
          }
        }
        // Refine every start by pattern search (step halving down to 0.5 degrees).
        minima.clear();
        for (const AngleCandidate& st : starts) {
          double a = st.angle, e = score(a);
          for (double step = 0.5 * (sweep_count > 0 ? kTwoPi / sweep_count : options.angle_cluster_tolerance);
               step >= final_step; step *= 0.5) {
            const double lo = score(a - step), hi = score(a + step);
            if (lo < e && lo <= hi) {
              a -= step;
              e = lo;
            } else if (hi < e) {
              a += step;
              e = hi;
            }
          }
          minima.push_back({wrap_angle_below_two_pi(a), e});
        }
        std::sort(minima.begin(), minima.end(), [](const AngleCandidate& a, const AngleCandidate& b) {
          return a.mismatch != b.mismatch ? a.mismatch < b.mismatch : a.angle < b.angle;
        });
        // Distinct alignments (closer ones merge into the better), best first, capped.
        std::vector<AngleCandidate> distinct;
        for (const AngleCandidate& m : minima) {
          bool near = false;
          for (const AngleCandidate& d : distinct) near = near || angle_gap(d.angle, m.angle) <= options.angle_cluster_tolerance;
          if (!near) distinct.push_back(m);
        }
        pair_clusters[p] += static_cast<long long>(distinct.size());
        int emitted = 0;
        for (const AngleCandidate& d : distinct) {
          if (emitted >= options.max_directions_per_pair || d.mismatch > options.max_alignment_mismatch) break;
          ++emitted;
          const CandidatePair& pair = result.pairs_after_descriptor[p];
          pair_seeds[p].push_back({pair.source, pair.target, d.angle, orientation, pair.descriptor_distance,
                                   d.mismatch, pair.context_distance});
        }
      }
    }
    add_done(range.size());
  });
  for (int p = 0; p < num_pairs; ++p) {
    result.direction_pairs += pair_directions[p];
    result.angle_clusters += pair_clusters[p];
    result.seeds.insert(result.seeds.end(), pair_seeds[p].begin(), pair_seeds[p].end());
  }
  return result;
}

}  // namespace rsym
