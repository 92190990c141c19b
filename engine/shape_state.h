// What flows through the detect graph: one ShapeState per shape, shared by pointer between
// the nodes that work on it in turn. Each stage writes only its own fields, and a later stage
// starts only after the earlier one has handed the shape on, so no field is written twice
// concurrently (the row blocks of the geodesic stage fill disjoint blocks of the table).
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <tbb/enumerable_thread_specific.h>

#include "engine/detect_parameters.h"
#include "engine/progress.h"
#include "io/mesh_preparation.h"
#include "io/result_file.h"
#include "kernels/halfedge_mesh.h"
#include "kernels/geodesic_table.h"
#include "kernels/poisson_sampling.h"
#include "kernels/seed_coverage.h"
#include "kernels/discrete_candidates.h"
#include "kernels/isometric_region_growing.h"
#include "kernels/slippage_analysis.h"
#include "kernels/symmetry_factored_embedding.h"

namespace rsym {

struct ShapeJob {
  std::string name;          // how messages name the shape (file name or builtin name)
  std::string input;         // mesh path, or "builtin:NAME" for a generated shape
  std::string output_path;   // final HDF5 path; written to a temporary first (io/output_file.h)
  std::string command_line;  // stored in the file
  DetectParameters parameters;
};

enum class ShapeStatus { kRunning, kDone, kInvalidInput, kOutputFailed, kSolverFailed, kCancelled };

enum Stage : int {
  kStageRead, kStagePrepare, kStageSample, kStageGeodesics, kStageSlippage, kStageCandidates,
  kStageRegionGrowing, kStageSymmetryMaps, kStageEmbedding, kStageWrite, kNumStages
};
inline const char* stage_name(int stage) {
  static const char* names[] = {"read", "prepare", "sample", "geodesics", "slippage",
                                "candidates", "region_growing", "symmetry_maps", "embedding", "write"};
  return names[stage];
}

// The parallel structure of one stage of one shape, for the scaling model (docs/SCALING.md):
// its jobs ran in `waves` (jobs of a wave run in parallel, a wave starts when the last finished);
// task_seconds sums the jobs' times, critical_seconds the longest job of each wave, and
// serial_seconds is the stage's time on one thread between waves (planning, merging), and
// beside_seconds the writer's work that runs beside the waves (compressing and writing the
// geodesic rows), which shares the threads. With p threads the stage takes at least
// serial + max(critical, (task + beside) / p) (tools/one-shape-model.py).
struct StageProfile {
  long long waves = 0, tasks = 0;
  double task_seconds = 0, critical_seconds = 0, serial_seconds = 0, beside_seconds = 0;
  // One wave whose jobs took `seconds` each.
  void add_wave(const std::vector<double>& seconds) {
    if (seconds.empty()) return;
    ++waves;
    tasks += static_cast<long long>(seconds.size());
    double longest = 0;
    for (double t : seconds) {
      task_seconds += t;
      longest = std::max(longest, t);
    }
    critical_seconds += longest;
  }
};

// A grown map that found (epsilon, r)-symmetric pairs (a row of /discrete/maps).
struct GrownMap {
  RegionGrowingSeed seed;
  double max_stretch = 0;
  std::vector<SymmetricSamplePair> pairs;
  std::vector<int> region, image;  // V and f on it (GrownRegion), for the symmetry maps
};

struct ShapeState {
  explicit ShapeState(ShapeJob j) : job(std::move(j)) {}

  ShapeJob job;

  // read_mesh
  TriangleMesh input_mesh;
  std::string input_format;
  std::string input_sha256;
  int polygons_triangulated = 0;
  // prepare_mesh
  PreparedMesh prepared;
  std::unique_ptr<HalfedgeMesh> halfedge;
  // sample_vertices; under --max-samples, the samples at s until the slippage disks are
  // measured, then the kept subset (keep_capped_samples_stage)
  PoissonSamplingResult samples;
  int samples_at_spacing = 0;  // how many samples s gave (more than the kept ones under the cap)
  // compute_geodesic_rows: block b of the table is filled by the job of block b (the rows of
  // every sample at s; restricted to the kept ones with the samples)
  GeodesicTable table;
  std::unique_ptr<tbb::enumerable_thread_specific<LocalGeodesicSolver>> solvers;
  std::chrono::steady_clock::time_point geodesics_started;
  int num_blocks = 0;
  std::atomic<int> blocks_remaining{0};
  std::atomic<long long> rows_done{0};
  long long table_entries = 0;  // set by the writer as rows are appended
  std::atomic<int> blocks_written{0};  // row blocks in the file (the writer counts them)
  // analyse_slippage: row s of slippage.eigenvalues is filled by the block that owns sample s
  SlippageResult slippage;
  std::vector<std::uint8_t> slippability;
  std::unique_ptr<tbb::enumerable_thread_specific<SlippageSolver>> slippage_solvers;
  std::chrono::steady_clock::time_point slippage_started;
  int num_slippage_blocks = 0;
  std::atomic<int> slippage_blocks_remaining{0};
  // find_candidates (Section 4.1): the pruned pairs and the seeds
  int non_slippable_samples = 0;
  DiscreteCandidates candidates;
  double epsilon = 0;             // Eq. 2, epsilon_factor x sample_spacing (set with the classes)
  double sample_spacing = 0;      // the samples' actual spacing (effective_sample_spacing)
  double slippage_threshold = 0;  // T in force (DetectParameters::slippage_threshold_in_force)
  // plan_seed_wave / grow_regions: seeds best first, grown in waves (engine/detect_graph.cpp)
  std::unique_ptr<tbb::enumerable_thread_specific<RegionGrowingSolver>> growers;
  std::unique_ptr<SeedCoverage> coverage;  // the maps kept so far
  std::vector<int> seed_order;             // indices into candidates.seeds
  std::size_t next_seed = 0;               // cursor into seed_order
  struct WaveSlot {
    GrownRegion grown;  // grown.seed is set when the wave is planned, the rest by grow_regions
    std::vector<SymmetricSamplePair> pairs;
    double seconds = 0;  // the job's time
  };
  std::vector<WaveSlot> wave;  // the wave in flight; slot i is written only by its job
  std::atomic<int> wave_jobs_remaining{0};
  int waves_done = 0;
  long long seeds_grown = 0, seeds_explained = 0, seeds_over_cap = 0, maps_redundant = 0;
  long long samples_grown = 0;  // sum of the grown regions' sizes (the growth budget)
  long long samples_grown_failed = 0;  // of seeds whose map was not kept
  long long symmetry_maps_regrown = 0;  // kept maps regrown to their full extent
  std::vector<SymmetricPair> symmetric_pairs;  // of every kept map, for the embedding
  std::vector<std::shared_ptr<const std::vector<GrownMap>>> kept_maps;  // per wave, in map-id order
  std::chrono::steady_clock::time_point growing_started;
  long long maps_found = 0, pairs_found = 0;  // set by the writer
  // assemble_symmetry_maps (kernels/symmetry_maps.h), on the input mesh's vertices
  std::vector<SymmetryMapRecord> symmetry_maps;
  // embed_symmetries (Section 4.2)
  SymmetryFactoredEmbedding embedding;

  // Several scales in one run (DetectParameters::radius_fractions): the scale in progress. Each
  // scale runs every stage from sampling on, as a run at that r alone would, and the writer
  // starts the next one once the scale is in the file (begin_next_scale).
  std::atomic<int> scale{0};
  std::array<double, kNumStages> scale_started_seconds{};  // stage_seconds when the scale began

  std::array<double, kNumStages> stage_seconds{};  // wall time of each stage for this shape (every scale)
  // The scale in progress: the parallel structure of the stages that run in waves of jobs
  // (geodesics, slippage, region growing, the symmetry maps' regrowth), and the job times of
  // the block stages (slot b written only by block b's job).
  std::array<StageProfile, kNumStages> profile{};
  std::vector<double> block_seconds;
  std::atomic<int> current_stage{-1};  // the stage last entered (-1: not started), for progress
  ShapeProgressCounters progress;      // the other live counts the progress line shows
  std::vector<std::string> warnings;

  // The first failure wins; later stages see failed() and pass the shape on untouched.
  void fail(ShapeStatus s, const std::string& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (status_ != ShapeStatus::kRunning) return;
    status_ = s;
    error_ = message;
  }
  void mark_done() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (status_ == ShapeStatus::kRunning) status_ = ShapeStatus::kDone;
  }
  bool failed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_ != ShapeStatus::kRunning && status_ != ShapeStatus::kDone;
  }
  ShapeStatus status() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_;
  }
  std::string error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
  }

  // Whether the scale in progress is the run's last.
  bool last_scale() const { return scale + 1 >= static_cast<int>(job.parameters.scales().size()); }

  // Moves on to the next scale: job.parameters take its radius_fraction, and everything from the
  // samples on (arrays, counts, progress) is cleared; the prepared mesh, the stage times, the
  // status and the warnings stay.
  void begin_next_scale() {
    const std::vector<double> fractions = job.parameters.scales();
    job.parameters.radius_fraction = fractions.at(static_cast<std::size_t>(scale + 1));
    release_scale_arrays();
    samples_at_spacing = 0;
    geodesics_started = {};
    num_blocks = 0;
    blocks_remaining = 0;
    rows_done = 0;
    table_entries = 0;
    blocks_written = 0;
    slippage_started = {};
    num_slippage_blocks = 0;
    slippage_blocks_remaining = 0;
    non_slippable_samples = 0;
    epsilon = sample_spacing = slippage_threshold = 0;
    next_seed = 0;
    wave_jobs_remaining = 0;
    waves_done = 0;
    seeds_grown = seeds_explained = seeds_over_cap = maps_redundant = 0;
    samples_grown = samples_grown_failed = symmetry_maps_regrown = 0;
    growing_started = {};
    maps_found = pairs_found = 0;
    progress.reset();
    profile = {};
    block_seconds.clear();
    scale_started_seconds = stage_seconds;
    ++scale;
  }

  // Frees the per-shape arrays (meshes, samples, tables, slippage) once the shape is closed and
  // reported, so a long batch holds only the small state of finished shapes. Counts, times,
  // status and warnings stay.
  void release_arrays() {
    input_mesh = TriangleMesh();
    prepared = PreparedMesh();
    halfedge.reset();
    release_scale_arrays();
  }


 private:
  // Frees the arrays of the scale in progress, from the samples to the embedding.
  void release_scale_arrays() {
    samples = PoissonSamplingResult();
    table = GeodesicTable();
    solvers.reset();
    slippage = SlippageResult();
    slippability = std::vector<std::uint8_t>();
    slippage_solvers.reset();
    candidates = DiscreteCandidates();
    growers.reset();
    coverage.reset();
    seed_order = std::vector<int>();
    wave = std::vector<WaveSlot>();
    symmetric_pairs = std::vector<SymmetricPair>();
    kept_maps.clear();
    symmetry_maps = std::vector<SymmetryMapRecord>();
    embedding = SymmetryFactoredEmbedding();
  }

  mutable std::mutex mutex_;
  ShapeStatus status_ = ShapeStatus::kRunning;
  std::string error_;
};

using ShapePtr = std::shared_ptr<ShapeState>;

// The discrete stages' counts by name, from candidates to pairs (Section 4.1): the attributes of
// /discrete and counts.discrete of a batch summary record use these names (docs/FORMAT.md).
inline std::vector<std::pair<std::string, long long>> discrete_counts(const ShapeState& shape) {
  const DiscreteCandidates& c = shape.candidates;
  return {{"non_slippable_samples", shape.non_slippable_samples},
          {"candidate_samples", static_cast<long long>(c.candidate_samples.size())},
          {"target_samples", c.target_samples},
          {"pairs_considered", c.pairs_considered},
          {"pairs_within_tau", c.pairs_within_tau},
          {"pairs_best_k", c.pairs_best_k},
          {"pairs_after_pruning", static_cast<long long>(c.pairs_after_descriptor.size())},
          {"direction_pairs", c.direction_pairs},
          {"seeds", static_cast<long long>(c.seeds.size())},
          {"seeds_grown", shape.seeds_grown},
          {"seeds_explained", shape.seeds_explained},
          {"seeds_over_cap", shape.seeds_over_cap},
          {"samples_grown", shape.samples_grown},
          {"samples_grown_failed", shape.samples_grown_failed},
          {"maps_redundant", shape.maps_redundant},
          {"maps", shape.maps_found},
          {"pairs", shape.pairs_found},
          {"symmetry_maps_regrown", shape.symmetry_maps_regrown},
          {"symmetry_maps", static_cast<long long>(shape.symmetry_maps.size())}};
}

}  // namespace rsym
