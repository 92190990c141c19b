#include "kernels/landmark_symmetry_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <queue>
#include <stdexcept>

#include <Eigen/Dense>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace rsym {
namespace {

using Field = std::vector<float>;  // whole-surface geodesic distance from one sample to every sample

// The mesh's edges as adjacency lists (compressed rows): each vertex's outgoing halfedges'
// heads and lengths, contiguous, for the Dijkstra solves below.
struct EdgeGraph {
  std::vector<int> offset;  // num_vertices + 1
  std::vector<int> head;
  std::vector<double> length;

  explicit EdgeGraph(const HalfedgeMesh& mesh) : offset(static_cast<std::size_t>(mesh.num_vertices()) + 1, 0) {
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      for (const int* h = mesh.outgoing_begin(v); h != mesh.outgoing_end(v); ++h) {
        head.push_back(mesh.head(*h));
        length.push_back(mesh.edge_length(*h));
      }
      offset[static_cast<std::size_t>(v) + 1] = static_cast<int>(head.size());
    }
  }
};

// Distances along mesh edges (Dijkstra) from sample s to every sample; samples it does not
// reach (another component) get `unreached`, a finite value far beyond any distance, so they
// never match a reached sample. Edge paths overestimate surface distances by a few percent, but
// alike on both sides of a symmetry; on TOSCA's posed meshes they gave better maps than the
// triangle-unfolding solver of local_geodesics.h (docs/DISCRETE.md), and cost less.
class EdgeDistances {
 public:
  explicit EdgeDistances(const EdgeGraph& graph) : graph_(graph), distance_(graph.offset.size() - 1) {}

  Field solve(const std::vector<int>& sample_vertex, int s, float unreached) {
    std::fill(distance_.begin(), distance_.end(), std::numeric_limits<double>::infinity());
    const int source = sample_vertex[static_cast<std::size_t>(s)];
    distance_[static_cast<std::size_t>(source)] = 0;
    heap_.push({0.0, source});
    while (!heap_.empty()) {
      const auto [d, u] = heap_.top();
      heap_.pop();
      if (d > distance_[static_cast<std::size_t>(u)]) continue;
      const int end = graph_.offset[static_cast<std::size_t>(u) + 1];
      for (int e = graph_.offset[static_cast<std::size_t>(u)]; e < end; ++e) {
        const int v = graph_.head[static_cast<std::size_t>(e)];
        const double through = d + graph_.length[static_cast<std::size_t>(e)];
        if (through < distance_[static_cast<std::size_t>(v)]) {
          distance_[static_cast<std::size_t>(v)] = through;
          heap_.push({through, v});
        }
      }
    }
    Field field(sample_vertex.size());
    for (std::size_t y = 0; y < sample_vertex.size(); ++y) {
      const double d = distance_[static_cast<std::size_t>(sample_vertex[y])];
      field[y] = std::isfinite(d) ? static_cast<float>(d) : unreached;
    }
    return field;
  }

 private:
  const EdgeGraph& graph_;
  std::vector<double> distance_;
  std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>> heap_;
};

// The field of each sample, solved on its first use and kept: the refinement rounds of
// different hypotheses pick many of the same samples. A field is a function of its sample
// alone (Dijkstra's distances do not depend on the order of equal keys), so which thread
// solves it does not matter.
class FieldCache {
 public:
  FieldCache(const HalfedgeMesh& mesh, const std::vector<int>& sample_vertex, float unreached)
      : graph_(mesh),
        sample_vertex_(sample_vertex),
        unreached_(unreached),
        fields_(sample_vertex.size()),
        solved_(sample_vertex.size()),
        solvers_([this] { return EdgeDistances(graph_); }) {}

  const Field& field(int s) {
    const std::size_t i = static_cast<std::size_t>(s);
    std::call_once(solved_[i], [&] { fields_[i] = solvers_.local().solve(sample_vertex_, s, unreached_); });
    return fields_[i];
  }

 private:
  EdgeGraph graph_;
  const std::vector<int>& sample_vertex_;
  float unreached_;
  std::vector<Field> fields_;
  std::vector<std::once_flag> solved_;
  tbb::enumerable_thread_specific<EdgeDistances> solvers_;
};

double median_of(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::infinity();
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
  return values[values.size() / 2];
}

// Step 2 of the file comment for the samples `xs`: image[i] and residual[i] of xs[i], one
// matrix product per block of 256 samples (|a - b|^2 = |a|^2 + |b|^2 - 2 a.b).
void match_signatures(const std::vector<Field>& from_landmark, const std::vector<Field>& from_image,
                      const std::vector<int>& xs, std::vector<int>& image, std::vector<double>& residual, bool parallel) {
  const int num_landmarks = static_cast<int>(from_landmark.size());
  const int num_samples = static_cast<int>(from_image.front().size());
  Eigen::MatrixXf targets(num_samples, num_landmarks);
  for (int k = 0; k < num_landmarks; ++k)
    for (int y = 0; y < num_samples; ++y) targets(y, k) = from_image[static_cast<std::size_t>(k)][static_cast<std::size_t>(y)];
  const Eigen::VectorXf target_norm = targets.rowwise().squaredNorm();
  image.assign(xs.size(), -1);
  residual.assign(xs.size(), std::numeric_limits<double>::infinity());
  constexpr std::size_t kBlock = 256;
  const std::size_t num_blocks = (xs.size() + kBlock - 1) / kBlock;
  const auto run_block = [&](std::size_t b) {
    const std::size_t first = b * kBlock, count = std::min(kBlock, xs.size() - first);
    Eigen::MatrixXf sources(num_landmarks, static_cast<Eigen::Index>(count));
    for (std::size_t i = 0; i < count; ++i)
      for (int k = 0; k < num_landmarks; ++k)
        sources(k, static_cast<Eigen::Index>(i)) = from_landmark[static_cast<std::size_t>(k)][static_cast<std::size_t>(xs[first + i])];
    const Eigen::MatrixXf dot = targets * sources;  // S x count
    for (std::size_t i = 0; i < count; ++i) {
      const auto column = dot.col(static_cast<Eigen::Index>(i));
      int best = 0;
      float best_value = std::numeric_limits<float>::infinity();
      for (int y = 0; y < num_samples; ++y) {
        const float value = target_norm(y) - 2 * column(y);
        if (value < best_value) {
          best_value = value;
          best = y;
        }
      }
      const double total = (targets.row(best).transpose() - sources.col(static_cast<Eigen::Index>(i))).squaredNorm();
      image[first + i] = best;
      residual[first + i] = std::sqrt(std::max(0.0, total) / num_landmarks);
    }
  };
  if (parallel)
    tbb::parallel_for(std::size_t(0), num_blocks, run_block);
  else
    for (std::size_t b = 0; b < num_blocks; ++b) run_block(b);
}

struct Hypothesis {
  int orientation = 1;
  std::vector<int> members;
  std::vector<int> landmarks, images;  // sample indices
  std::vector<Field> from_landmark, from_image;
  double score = std::numeric_limits<double>::infinity();  // median residual on the scoring samples
  bool valid = false;
};

}  // namespace

std::optional<LandmarkSymmetryMap> landmark_symmetry_map(const HalfedgeMesh& mesh, const std::vector<int>& sample_vertex,
                                                         const std::vector<std::vector<SampleCorrespondence>>& candidate_sets,
                                                         const LandmarkSymmetryMapOptions& options) {
  const double r = options.radius;
  if (!(r > 0) || !std::isfinite(r)) throw std::invalid_argument("landmark_symmetry_map: radius must be finite and > 0");
  if (!(options.tolerance > 0) || !(options.relative_tolerance >= 0) || !(options.min_motion >= 0) ||
      !(options.max_residual > 0) || !std::isfinite(options.tolerance) || !std::isfinite(options.relative_tolerance) ||
      !std::isfinite(options.min_motion) || !std::isfinite(options.max_residual))
    throw std::invalid_argument("landmark_symmetry_map: tolerances must be finite and > 0");
  if (options.landmarks < 3 || options.starts < 1 || options.max_candidates < 3 || options.refinements < 0 ||
      options.scoring_samples < 1)
    throw std::invalid_argument("landmark_symmetry_map: needs landmarks >= 3, starts >= 1, max_candidates >= 3, scoring_samples >= 1");
  const int num_samples = static_cast<int>(sample_vertex.size());
  for (const auto& set : candidate_sets)
    for (const SampleCorrespondence& c : set)
      if (c.source < 0 || c.source >= num_samples || c.target < 0 || c.target >= num_samples)
        throw std::invalid_argument("landmark_symmetry_map: a correspondence's sample is out of range");
  if (num_samples < 3) return std::nullopt;
  const float unreached = static_cast<float>(1e3 * r);

  // The candidates of each (set, orientation).
  std::vector<std::vector<SampleCorrespondence>> groups;
  for (const auto& set : candidate_sets)
    for (const int orientation : {-1, 1}) {
      std::vector<SampleCorrespondence> group;
      for (const SampleCorrespondence& c : set)
        if ((c.orientation >= 0 ? 1 : -1) == orientation && static_cast<int>(group.size()) < options.max_candidates)
          group.push_back(c);
      if (group.size() >= 3) groups.push_back(std::move(group));
    }
  if (groups.empty()) return std::nullopt;
  // The fields of all the candidates' samples, solved in parallel up front.
  std::vector<char> listed(static_cast<std::size_t>(num_samples), 0);
  std::vector<int> field_samples;
  for (const auto& group : groups)
    for (const SampleCorrespondence& c : group)
      for (const int s : {c.source, c.target})
        if (!listed[static_cast<std::size_t>(s)]) {
          listed[static_cast<std::size_t>(s)] = 1;
          field_samples.push_back(s);
        }
  FieldCache cache(mesh, sample_vertex, unreached);
  tbb::parallel_for(std::size_t(0), field_samples.size(), [&](std::size_t i) { cache.field(field_samples[i]); });
  const auto field_of = [&](int s) -> const Field& { return cache.field(s); };

  // Step 1: consensus, `starts` hypotheses per group.
  std::vector<Hypothesis> hypotheses;
  for (const auto& group : groups) {
    const int n = static_cast<int>(group.size());
    Eigen::MatrixXd source_distance(n, n), target_distance(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        // Symmetrized: the two solves of a pair differ by the discretization.
        source_distance(i, j) = 0.5 * (field_of(group[i].source)[group[j].source] + field_of(group[j].source)[group[i].source]);
        target_distance(i, j) = 0.5 * (field_of(group[i].target)[group[j].target] + field_of(group[j].target)[group[i].target]);
      }
    Eigen::MatrixXd affinity = Eigen::MatrixXd::Zero(n, n);
    std::vector<std::vector<char>> consistent(static_cast<std::size_t>(n), std::vector<char>(static_cast<std::size_t>(n), 0));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double ds = source_distance(i, j), dt = target_distance(i, j);
        const double tol = options.tolerance * r + options.relative_tolerance * std::max(ds, dt);
        if (i != j && ds >= 2 * r) affinity(i, j) = std::exp(-((ds - dt) / tol) * ((ds - dt) / tol));
        consistent[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = std::abs(ds - dt) < 0.5 * tol && ds > r;
      }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(affinity);
    const Eigen::VectorXd leading = eigen.eigenvectors().col(n - 1).cwiseAbs();
    std::vector<int> rank(static_cast<std::size_t>(n));
    std::iota(rank.begin(), rank.end(), 0);
    std::stable_sort(rank.begin(), rank.end(), [&](int a, int b) { return leading(a) > leading(b); });
    for (int s = 0; s < std::min(options.starts, n); ++s) {
      std::vector<int> chosen{rank[static_cast<std::size_t>(s)]};
      for (const int i : rank) {
        if (static_cast<int>(chosen.size()) >= options.landmarks) break;
        if (i == chosen.front()) continue;
        bool fits = true;
        for (const int c : chosen) fits = fits && consistent[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)];
        if (fits) chosen.push_back(i);
      }
      if (chosen.size() < 3) continue;
      Hypothesis h;
      h.orientation = group.front().orientation >= 0 ? 1 : -1;
      for (const int c : chosen) {
        const SampleCorrespondence& corr = group[static_cast<std::size_t>(c)];
        h.landmarks.push_back(corr.source);
        h.images.push_back(corr.target);
        h.from_landmark.push_back(field_of(corr.source));
        h.from_image.push_back(field_of(corr.target));
        if (std::find(h.members.begin(), h.members.end(), corr.map) == h.members.end()) h.members.push_back(corr.map);
      }
      hypotheses.push_back(std::move(h));
    }
  }
  if (hypotheses.empty()) return std::nullopt;

  // Steps 2 and 3 on the scoring samples, each hypothesis on its own.
  std::vector<int> scoring;
  const int step = std::max(1, (num_samples + options.scoring_samples - 1) / options.scoring_samples);
  for (int x = 0; x < num_samples; x += step) scoring.push_back(x);
  tbb::parallel_for(std::size_t(0), hypotheses.size(), [&](std::size_t hi) {
    Hypothesis& h = hypotheses[hi];
    std::vector<int> xs = scoring;
    xs.push_back(h.landmarks.front());  // the start, whose image each round re-derives
    std::vector<int> image;
    std::vector<double> residual;
    for (int round = 0;; ++round) {
      match_signatures(h.from_landmark, h.from_image, xs, image, residual, false);
      h.score = median_of(residual);
      if (round == options.refinements) break;
      const double median = h.score;
      std::vector<std::size_t> good;
      for (std::size_t i = 0; i < xs.size(); ++i)
        if (residual[i] < median) good.push_back(i);
      if (good.empty()) break;
      // The start, then a farthest-point sample of the good samples, each with its current image.
      const std::size_t start = xs.size() - 1;
      std::vector<std::size_t> picked{start};
      std::vector<Field> from_landmark{h.from_landmark.front()};
      std::vector<float> nearest(from_landmark.front());
      while (static_cast<int>(picked.size()) < options.landmarks) {
        std::size_t far = good.front();
        for (const std::size_t i : good)
          if (nearest[static_cast<std::size_t>(xs[i])] > nearest[static_cast<std::size_t>(xs[far])]) far = i;
        if (!(nearest[static_cast<std::size_t>(xs[far])] > 0)) break;
        picked.push_back(far);
        from_landmark.push_back(cache.field(xs[far]));
        for (int y = 0; y < num_samples; ++y)
          nearest[static_cast<std::size_t>(y)] = std::min(nearest[static_cast<std::size_t>(y)], from_landmark.back()[static_cast<std::size_t>(y)]);
      }
      h.landmarks.clear();
      h.images.clear();
      h.from_image.clear();
      for (const std::size_t i : picked) {
        h.landmarks.push_back(xs[i]);
        h.images.push_back(image[i]);
        h.from_image.push_back(cache.field(image[i]));
      }
      h.from_landmark = std::move(from_landmark);
    }
    std::vector<double> motion;
    for (std::size_t k = 0; k < h.landmarks.size(); ++k)
      motion.push_back(h.from_landmark[k][static_cast<std::size_t>(h.images[k])]);
    h.valid = median_of(motion) >= options.min_motion * r;
  });

  const Hypothesis* best = nullptr;
  for (const Hypothesis& h : hypotheses)
    if (h.valid && (!best || h.score < best->score)) best = &h;
  if (!best) return std::nullopt;

  std::vector<int> all(static_cast<std::size_t>(num_samples));
  std::iota(all.begin(), all.end(), 0);
  std::vector<int> image;
  std::vector<double> residual;
  match_signatures(best->from_landmark, best->from_image, all, image, residual, true);
  LandmarkSymmetryMap result;
  result.orientation = best->orientation;
  result.members = best->members;
  result.image.assign(static_cast<std::size_t>(num_samples), -1);
  for (int x = 0; x < num_samples; ++x)
    if (residual[static_cast<std::size_t>(x)] <= options.max_residual * r) {
      result.image[static_cast<std::size_t>(x)] = image[static_cast<std::size_t>(x)];
      ++result.domain_size;
    }
  return result;
}

}  // namespace rsym
