// The detect flow graph.
//
//   job_source -> shape_limiter -> read_mesh -> prepare_mesh -> sample_vertices
//     -> split_into_row_blocks --(row blocks)--> compute_geodesic_rows --(blocks)--> write_results
//     -> split_into_disk_blocks --(disk blocks)--> analyse_slippage       (after the last row block)
//     -> find_candidates -> plan_seed_wave --(seeds of one wave)--> grow_regions
//          grow_regions --(wave grown)--> plan_seed_wave --(the wave's new maps)--> write_results
//     -> embed_symmetries -> finish_shape --(shape finished)--> write_results (after the last wave)
//   write_results --(shape closed)--> shape_limiter.decrementer()
// A splitter whose shape has nothing to compute (it failed, or has no samples) hands the shape
// straight to the next splitter or to finish_shape.
//
// Seeds grow in waves of a fixed size (seeds_per_wave, never the thread count): the seeds of a
// wave grow in parallel, then plan_seed_wave keeps, in seed order, the maps no earlier map
// explains (kernels/seed_coverage.h) and drops the later seeds they explain before choosing
// the next wave. The result is therefore the same for every thread count.
//
// I/O nodes (read_mesh, write_results) are serial: HDF5 is not thread-safe and parallel
// reads only thrash the disk. Compute nodes are unlimited: the per-sample geodesic rows of
// every shape in flight share the cores. Every body catches its shape's failure and marks
// the shape, so one bad mesh never cancels the graph (an escaping exception would).
#include "engine/detect_graph.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include <tbb/flow_graph.h>

#include "io/mesh_reader.h"
#include "io/result_file.h"
#include "io/sha256.h"
#include "kernels/candidate_selection.h"
#include "kernels/errors.h"
#include "kernels/seed_coverage.h"
#include "kernels/seed_order.h"
#include "kernels/shape_generators.h"

namespace rsym {
namespace {

namespace flow = tbb::flow;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

constexpr const char* kBuiltinPrefix = "builtin:";

// A contiguous range of samples of one shape (geodesic rows, or slippage disks): the unit of
// parallel work inside a stage.
struct SampleBlock {
  ShapePtr shape;
  int block = 0;
  int begin = 0, end = 0;
};

// Splits `count` items (samples, seeds) of a shape into blocks of per_block on port 0, after setting the
// stage's block count and countdown; a shape with nothing to compute (failed, or no samples)
// goes on port 1 straight to the next stage.
template <class Ports>
void emit_sample_blocks(const ShapePtr& shape, int count, int per_block, int& num_blocks,
                        std::atomic<int>& remaining, Ports& out) {
  per_block = std::max(1, per_block);
  num_blocks = shape->failed() ? 0 : (count + per_block - 1) / per_block;
  remaining = num_blocks;
  if (num_blocks == 0) {
    std::get<1>(out).try_put(shape);
    return;
  }
  for (int b = 0; b < num_blocks; ++b)
    std::get<0>(out).try_put(SampleBlock{shape, b, b * per_block, std::min(count, (b + 1) * per_block)});
}

// One seed of a shape's current wave: grow_regions grows shape->wave[slot].
struct SeedJob {
  ShapePtr shape;
  int slot = 0;
};

// To the writer: a block of geodesic rows or the new maps of a wave are ready, or the shape
// is finished.
struct WriterMessage {
  enum Kind { kGeodesicRows, kGrownMaps, kShapeFinished };
  ShapePtr shape;
  Kind kind = kShapeFinished;
  int block = -1;  // row block, or wave
  std::shared_ptr<const std::vector<GrownMap>> maps;  // kGrownMaps
};

// Runs a stage body for a shape unless it already failed; converts exceptions into the
// shape's status so they never escape into the graph.
template <class Body>
void run_stage(ShapeState& shape, int stage, const std::atomic<bool>* interrupted, Body&& body) {
  if (shape.failed()) return;
  if (interrupted && interrupted->load()) {
    shape.fail(ShapeStatus::kCancelled, "interrupted");
    return;
  }
  shape.current_stage = stage;
  const auto start = Clock::now();
  try {
    body();
  } catch (const InvalidInputException& e) {
    shape.fail(ShapeStatus::kInvalidInput, e.what());
  } catch (const OutputException& e) {
    shape.fail(ShapeStatus::kOutputFailed, e.what());
  } catch (const SolverException& e) {
    shape.fail(ShapeStatus::kSolverFailed, e.what());
  } catch (const std::bad_alloc&) {
    shape.fail(ShapeStatus::kSolverFailed, shape.job.name + ": out of memory in stage " +
                                               stage_name(stage));
  } catch (const std::exception& e) {
    shape.fail(ShapeStatus::kSolverFailed,
               shape.job.name + ": internal error in stage " + stage_name(stage) + ": " + e.what());
  }
  shape.stage_seconds[stage] += seconds_since(start);
}

void warn(ShapeState& shape, const DetectGraphOptions& options, const std::string& message) {
  shape.warnings.push_back(message);
  if (options.print_warnings) {
    if (options.progress) options.progress->clear();
    std::fprintf(stderr, "rsym: warning: %s\n", message.c_str());
  }
}

// ---- stage bodies -------------------------------------------------------------------------

void read_mesh_stage(ShapeState& shape) {
  const std::string& input = shape.job.input;
  if (input.rfind(kBuiltinPrefix, 0) == 0) {
    const std::string name = input.substr(std::string(kBuiltinPrefix).size());
    try {
      shape.input_mesh = make_builtin_shape(name);
    } catch (const std::invalid_argument& e) {
      throw InvalidInputException(input + ": " + e.what());
    }
    shape.input_format = "builtin";
    // Hash of the generated arrays: identifies the shape as a file hash would.
    std::string bytes(reinterpret_cast<const char*>(shape.input_mesh.vertices.data()),
                      sizeof(double) * shape.input_mesh.vertices.size());
    bytes.append(reinterpret_cast<const char*>(shape.input_mesh.faces.data()),
                 sizeof(int) * shape.input_mesh.faces.size());
    shape.input_sha256 = sha256_hex(bytes.data(), bytes.size());
    return;
  }
  MeshReadResult read = read_mesh(input);
  shape.input_mesh = std::move(read.mesh);
  shape.input_format = read.format;
  shape.polygons_triangulated = read.polygons_triangulated;
  shape.input_sha256 = sha256_file_hex(input);
}

void prepare_mesh_stage(ShapeState& shape, const DetectGraphOptions& options) {
  const DetectParameters& p = shape.job.parameters;
  MeshPreparationOptions preparation;
  preparation.target_area = p.target_area;
  preparation.remesh_edge_length = p.remesh_edge_length;
  preparation.max_faces = p.max_faces;
  try {
    shape.prepared = prepare_mesh(shape.input_mesh, preparation);
    shape.halfedge = std::make_unique<HalfedgeMesh>(shape.prepared.mesh);
  } catch (const InvalidInputException& e) {
    throw InvalidInputException(shape.job.input + ": " + e.what());
  }
  if (shape.prepared.isolated_vertices_dropped > 0) {
    warn(shape, options, shape.job.input + ": dropped " +
                             std::to_string(shape.prepared.isolated_vertices_dropped) +
                             " isolated vertices");
  }
  if (shape.prepared.non_manifold_vertices_split > 0) {
    warn(shape, options, shape.job.input + ": split " + std::to_string(shape.prepared.non_manifold_vertices_split) +
                             " non-manifold vertices (surfaces touching at a point) into one copy per fan");
  }
  shape.input_mesh = TriangleMesh();  // the prepared mesh and the vertex maps replace it
}

void sample_vertices_stage(ShapeState& shape, const DetectGraphOptions& options) {
  const DetectParameters& p = shape.job.parameters;
  PoissonSamplingOptions sampling;
  sampling.spacing = p.spacing();
  sampling.seed = p.seed;
  shape.samples = poisson_disk_sample_vertices(*shape.halfedge, sampling);
  if (shape.samples.every_vertex_is_sample) {
    char message[256];
    std::snprintf(message, sizeof message,
                  "the mesh is coarser than the sample spacing s = %.4g (mean edge length %.4g): "
                  "every vertex is a sample",
                  p.spacing(), shape.halfedge->mean_edge_length());
    warn(shape, options, shape.job.input + ": " + message);
  }
}

std::vector<double> tangent_frames(const HalfedgeMesh& mesh, const std::vector<int>& samples) {
  std::vector<double> frames(6 * samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    Eigen::Vector3d e1, e2;
    mesh.tangent_axes(samples[i], e1, e2);
    for (int c = 0; c < 3; ++c) {
      frames[6 * i + c] = e1[c];
      frames[6 * i + 3 + c] = e2[c];
    }
  }
  return frames;
}

// The serial writer's own state: one open results file per shape in flight.
struct ResultWriterState {
  // Blocks of one stream (geodesic rows, grown maps) reach the file in block order.
  struct BlockOrder {
    std::set<int> ready;
    int next = 0;
  };
  struct OpenFile {
    std::unique_ptr<ResultFileWriter> file;
    BlockOrder rows;
    std::map<int, std::shared_ptr<const std::vector<GrownMap>>> pending_maps;  // by wave
    int next_wave = 0;
    bool discrete_started = false;
  };
  std::map<const ShapeState*, OpenFile> open;
  std::set<const ShapeState*> closed;
};

ResultFileWriter& ensure_open(ResultWriterState::OpenFile& slot, ShapeState& shape) {
  if (slot.file) return *slot.file;
  const DetectParameters& p = shape.job.parameters;
  slot.file = std::make_unique<ResultFileWriter>(shape.job.output_path);
  ResultHeader header;
  header.rsym_version = RSYM_VERSION;
  header.command_line = shape.job.command_line;
  header.created_utc = utc_timestamp();
  header.input_path = shape.job.input;
  header.input_sha256 = shape.input_sha256;
  header.parameters_json = p.to_json();
  header.area_scale = shape.prepared.area_scale;
  header.intrinsic_radius = p.intrinsic_radius();
  header.radius = p.radius();
  header.sample_spacing = p.spacing();
  slot.file->write_header(header);
  slot.file->write_mesh(shape.prepared.mesh, shape.prepared.input_vertex,
                        shape.prepared.nearest_processed_vertex);
  slot.file->write_samples(shape.samples.sample_vertex,
                           tangent_frames(*shape.halfedge, shape.samples.sample_vertex));
  slot.file->begin_geodesics(p.table_radius());
  return *slot.file;
}

// Section 4.1: the non-slippable samples thinned into sources and targets
// (kernels/candidate_selection.h), then point and direction pruning into seeds.
void find_candidates_stage(ShapeState& shape) {
  const DetectParameters& p = shape.job.parameters;
  CandidateSelectionOptions selection_options;
  selection_options.candidate_spacing = p.candidate_spacing_fraction * p.radius();
  selection_options.max_candidates = p.max_candidates;
  selection_options.target_spacing = p.target_spacing_fraction * p.radius();
  selection_options.rank_every_source = p.seeds_per_source_turn > 0;
  const CandidateSelection selection =
      select_candidates(shape.table, shape.slippability, shape.slippage.eigenvalues, selection_options);
  shape.non_slippable_samples = static_cast<int>(selection.non_slippable.size());
  DiscreteCandidatesOptions candidates;
  candidates.radius = p.radius();
  candidates.max_directions_per_pair = p.alignments_per_pair;
  candidates.max_descriptor_distance = p.wks_tolerance;
  candidates.best_matches_per_sample = p.best_matches;
  candidates.context_radius = p.context_rings > 0 ? p.table_radius() : 0.0;
  candidates.context_rings = p.context_rings;  // checked by the kernel only when the radius is > 0
  candidates.wave_kernel.max_energy_factor = p.wks_max_energy_factor;
  shape.candidates = find_discrete_candidates(*shape.halfedge, shape.samples.sample_vertex, shape.table,
                                              selection.candidates, candidates, selection.targets);
  const double spacing = effective_sample_spacing(shape.table);
  shape.epsilon = p.epsilon_factor * spacing;
  RegionGrowingOptions growing;
  growing.radius = p.radius();
  growing.table_radius = p.table_radius();
  growing.epsilon = shape.epsilon;
  growing.spacing = spacing;
  growing.max_region = p.max_region;
  growing.max_growth_distance = p.growth_radius_factor * p.radius();
  const GeodesicTable* table = &shape.table;
  shape.growers = std::make_unique<tbb::enumerable_thread_specific<RegionGrowingSolver>>(
      [table, growing] { return RegionGrowingSolver(*table, growing); });
  SeedCoverageOptions coverage;
  coverage.position_tolerance = p.coverage_spacings * spacing;
  shape.coverage = std::make_unique<SeedCoverage>(shape.table, coverage);
  // Best seeds first, sources taking turns (kernels/seed_order.h). The map a good seed grows
  // explains the worse seeds of the same symmetry, which are never grown.
  shape.seed_order = order_seeds(shape.candidates.seeds, selection.source_rank, p.seeds_per_source_turn);
  shape.next_seed = 0;
}

// After a wave: its grown maps in seed order, each kept unless a map kept before it (in this
// or an earlier wave) explains its seed. Returns the kept maps for the writer.
std::shared_ptr<const std::vector<GrownMap>> keep_new_maps(ShapeState& shape) {
  auto kept = std::make_shared<std::vector<GrownMap>>();
  for (ShapeState::WaveSlot& slot : shape.wave) {
    shape.samples_grown += static_cast<long long>(slot.grown.region.size());
    if (slot.pairs.empty()) continue;
    if (shape.coverage->covers(slot.grown.seed)) {
      ++shape.maps_redundant;
      continue;
    }
    shape.coverage->add(slot.grown);
    for (const SymmetricSamplePair& pair : slot.pairs) shape.symmetric_pairs.push_back({pair.sample, pair.image});
    kept->push_back({slot.grown.seed, static_cast<int>(slot.grown.region.size()), slot.grown.max_stretch,
                     std::move(slot.pairs)});
  }
  shape.wave.clear();
  return kept;
}

// The next wave: up to seeds_per_wave seeds, in seed order, that no kept map explains.
void choose_next_wave(ShapeState& shape) {
  const std::vector<RegionGrowingSeed>& seeds = shape.candidates.seeds;
  const std::size_t wave_size = static_cast<std::size_t>(std::max(1, shape.job.parameters.seeds_per_wave));
  while (shape.next_seed < shape.seed_order.size() && shape.wave.size() < wave_size) {
    const RegionGrowingSeed& seed = seeds[shape.seed_order[shape.next_seed++]];
    if (shape.coverage->covers(seed)) {
      ++shape.seeds_explained;
      continue;
    }
    const DetectParameters& p = shape.job.parameters;
    if ((p.max_seeds_grown > 0 && shape.seeds_grown >= p.max_seeds_grown) ||
        (p.max_grown_samples > 0 && shape.samples_grown >= p.max_grown_samples)) {
      shape.seeds_over_cap = static_cast<long long>(shape.seed_order.size() - shape.next_seed + 1);
      shape.next_seed = shape.seed_order.size();
      break;
    }
    ShapeState::WaveSlot slot;
    slot.grown.seed = seed;
    shape.wave.push_back(std::move(slot));
    ++shape.seeds_grown;
  }
}

// Section 4.2: approximate equivalence classes from every detected pair.
void embed_symmetries_stage(ShapeState& shape) {
  const DetectParameters& p = shape.job.parameters;
  // Pairs found by several maps repeat; the kernel deduplicates them (its image lists).
  const std::vector<SymmetricPair> pairs = std::move(shape.symmetric_pairs);
  SymmetryFactoredEmbeddingOptions embedding;
  embedding.sigma = p.sfe_sigma;
  embedding.diameter = 2 * p.intrinsic_radius();
  embedding.num_eigenpairs = std::min<int>(p.sfe_dimensions, shape.table.num_rows());
  // Without pairs C~ is the identity: every sample is its own class and any basis is an
  // embedding, so the embedding stays S x 0 rather than an arbitrary basis, and no /sfe
  // group is written (docs/FORMAT.md).
  if (pairs.empty()) {
    shape.embedding.coordinates.resize(shape.table.num_rows(), 0);
    shape.embedding.eigenvalues.resize(0);
    return;
  }
  if (embedding.num_eigenpairs > 0) shape.embedding = compute_symmetry_factored_embedding(shape.table, pairs, embedding);
}

void write_slippage(ResultFileWriter& file, const ShapeState& shape) {
  const DetectParameters& p = shape.job.parameters;
  SlippageRecord record;
  record.eigenvalues = &shape.slippage.eigenvalues;
  record.slippability = &shape.slippability;
  record.disk_size = &shape.slippage.disk_size;
  record.mean_eigenvalue = &shape.slippage.mean_eigenvalue;
  record.threshold = p.effective_slippage_threshold();
  record.threshold_rule = p.slippage_threshold >= 0 ? "user override (--slippage-threshold)"
                                                    : slippage_threshold_rule_description();
  record.radius = p.radius();
  file.write_slippage(record);
}

void write_candidates(ResultFileWriter& file, const ShapeState& shape) {
  DiscreteRecord record;
  record.candidates = &shape.candidates;
  record.epsilon = shape.epsilon;
  file.begin_discrete(record);
}

void write_grown_maps(ResultFileWriter& file, ShapeState& shape, const std::vector<GrownMap>& maps) {
  for (const GrownMap& map : maps) file.append_grown_map(map.seed, map.region_size, map.max_stretch, map.pairs);
  shape.maps_found = file.maps_written();
  shape.pairs_found = file.pairs_written();
}

void write_embedding(ResultFileWriter& file, const ShapeState& shape) {
  file.end_discrete();
  file.write_counts("/discrete", discrete_counts(shape));
  // No pairs: no embedding (C~ would be the identity), so no /sfe group (docs/FORMAT.md).
  if (shape.embedding.coordinates.cols() > 0)
    file.write_embedding(shape.embedding.coordinates, shape.embedding.eigenvalues,
                         shape.job.parameters.sfe_sigma);
}

// Stage wall times so far; the write stage includes this message's work up to now.
void write_timing(ResultFileWriter& file, const ShapeState& shape, double current_write_seconds) {
  std::vector<std::pair<std::string, double>> seconds;
  for (int stage = 0; stage < kNumStages; ++stage)
    seconds.emplace_back(stage_name(stage), shape.stage_seconds[stage] +
                                                (stage == kStageWrite ? current_write_seconds : 0.0));
  file.write_timing(seconds);
}

}  // namespace

std::vector<ShapePtr> run_detect_graph(const std::vector<ShapeJob>& jobs,
                                       const DetectGraphOptions& options) {
  std::vector<ShapePtr> shapes;
  for (const ShapeJob& job : jobs) shapes.push_back(std::make_shared<ShapeState>(job));
  return run_detect_graph(std::move(shapes), options);
}

std::vector<ShapePtr> run_detect_graph(std::vector<ShapePtr> shapes, const DetectGraphOptions& options) {
  const std::atomic<bool>* interrupted = options.interrupted;
  ResultWriterState writer_state;

  // ---- node types: what flows in and out ----
  using JobSource = flow::input_node<ShapePtr>;                 // () -> shape
  using ShapeLimiter = flow::limiter_node<ShapePtr>;            // shape -> shape, bounded
  using ShapeStage = flow::function_node<ShapePtr, ShapePtr>;   // shape -> shape
  using BlockSplitter = flow::multifunction_node<ShapePtr, std::tuple<SampleBlock, ShapePtr>>;
  using RowBlockStage = flow::multifunction_node<SampleBlock, std::tuple<WriterMessage, ShapePtr>>;
  using DiskBlockStage = flow::multifunction_node<SampleBlock, std::tuple<ShapePtr>>;
  using SeedWavePlanner = flow::multifunction_node<ShapePtr, std::tuple<SeedJob, WriterMessage, ShapePtr>>;
  using SeedStage = flow::multifunction_node<SeedJob, std::tuple<ShapePtr>>;
  using FinishStage = flow::function_node<ShapePtr, WriterMessage>;
  using ResultWriter = flow::multifunction_node<WriterMessage, std::tuple<flow::continue_msg>>;

  flow::graph graph;

  // ---- nodes, by role ----
  std::size_t next_job = 0;
  JobSource job_source(graph, [&](tbb::flow_control& control) -> ShapePtr {
    if (next_job == shapes.size() || (interrupted && interrupted->load())) {
      control.stop();
      return nullptr;
    }
    return shapes[next_job++];
  });

  ShapeLimiter shape_limiter(graph, static_cast<std::size_t>(std::max(1, options.max_shapes_in_flight)));

  ShapeStage read_mesh(graph, flow::serial, [&](ShapePtr shape) {
    run_stage(*shape, kStageRead, interrupted, [&] { read_mesh_stage(*shape); });
    return shape;
  });

  ShapeStage prepare_mesh(graph, flow::unlimited, [&](ShapePtr shape) {
    run_stage(*shape, kStagePrepare, interrupted, [&] { prepare_mesh_stage(*shape, options); });
    return shape;
  });

  ShapeStage sample_vertices(graph, flow::unlimited, [&](ShapePtr shape) {
    run_stage(*shape, kStageSample, interrupted, [&] { sample_vertices_stage(*shape, options); });
    return shape;
  });

  BlockSplitter split_into_row_blocks(
      graph, flow::unlimited, [&](ShapePtr shape, BlockSplitter::output_ports_type& out) {
        int num_rows = 0;
        run_stage(*shape, kStageGeodesics, interrupted, [&] {
          num_rows = static_cast<int>(shape->samples.sample_vertex.size());
          shape->table = GeodesicTable(num_rows, shape->job.parameters.rows_per_block,
                                       shape->job.parameters.table_radius());
          shape->solvers = std::make_unique<tbb::enumerable_thread_specific<LocalGeodesicSolver>>(
              [mesh = shape->halfedge.get()] { return LocalGeodesicSolver(*mesh); });
        });
        shape->geodesics_started = Clock::now();
        emit_sample_blocks(shape, num_rows, shape->job.parameters.rows_per_block, shape->num_blocks,
                           shape->blocks_remaining, out);
      });

  RowBlockStage compute_geodesic_rows(
      graph, flow::unlimited, [&](const SampleBlock& job, RowBlockStage::output_ports_type& out) {
        ShapeState& shape = *job.shape;
        if (!shape.failed() && !(interrupted && interrupted->load())) {
          try {
            compute_geodesic_block(shape.solvers->local(), shape.samples.sample_vertex,
                                   shape.samples.sample_of_vertex, job.block, shape.table);
            shape.rows_done += job.end - job.begin;
          } catch (const std::exception& e) {
            shape.fail(ShapeStatus::kSolverFailed, shape.job.name + ": geodesic tables: " + e.what());
          }
        } else if (!shape.failed()) {
          shape.fail(ShapeStatus::kCancelled, "interrupted");
        }
        std::get<0>(out).try_put(WriterMessage{job.shape, WriterMessage::kGeodesicRows, job.block, nullptr});
        if (--shape.blocks_remaining == 0) {  // the shape's last block: tables complete
          shape.stage_seconds[kStageGeodesics] += seconds_since(shape.geodesics_started);
          shape.solvers.reset();
          std::get<1>(out).try_put(job.shape);
        }
      });

  BlockSplitter split_into_disk_blocks(
      graph, flow::unlimited, [&](ShapePtr shape, BlockSplitter::output_ports_type& out) {
        int num_samples = 0;
        run_stage(*shape, kStageSlippage, interrupted, [&] {
          const DetectParameters& p = shape->job.parameters;
          num_samples = static_cast<int>(shape->samples.sample_vertex.size());
          SlippageOptions slippage;
          slippage.radius = p.radius();
          slippage.num_eigenvalues = p.slippage_eigenvalues;
          shape->slippage = empty_slippage_result(num_samples, slippage);
          shape->slippage_solvers =
              std::make_unique<tbb::enumerable_thread_specific<SlippageSolver>>(slippage);
        });
        shape->slippage_started = Clock::now();
        emit_sample_blocks(shape, num_samples, shape->job.parameters.rows_per_block,
                           shape->num_slippage_blocks, shape->slippage_blocks_remaining, out);
      });

  // Section 3: the spectrum of the stretch Hessian (Eq. 9) of every sample's r-disk.
  DiskBlockStage analyse_slippage(
      graph, flow::unlimited, [&](const SampleBlock& job, DiskBlockStage::output_ports_type& out) {
        ShapeState& shape = *job.shape;
        if (!shape.failed() && !(interrupted && interrupted->load())) {
          try {
            analyse_slippage_samples(shape.slippage_solvers->local(), shape.table, job.begin, job.end,
                                     shape.slippage);
          } catch (const SolverException& e) {
            shape.fail(ShapeStatus::kSolverFailed, shape.job.name + ": slippage: " + e.what());
          } catch (const std::exception& e) {
            shape.fail(ShapeStatus::kSolverFailed, shape.job.name + ": slippage: " + e.what());
          }
        } else if (!shape.failed()) {
          shape.fail(ShapeStatus::kCancelled, "interrupted");
        }
        if (--shape.slippage_blocks_remaining == 0) {  // the shape's last disk block
          if (!shape.failed()) {
            shape.slippability = classify_slippability(
                shape.slippage.eigenvalues, shape.job.parameters.effective_slippage_threshold());
          }
          shape.slippage_solvers.reset();
          shape.stage_seconds[kStageSlippage] += seconds_since(shape.slippage_started);
          std::get<0>(out).try_put(job.shape);
        }
      });

  // Section 4.1: candidate pairs and seeds, from the non-slippable samples.
  ShapeStage find_candidates(graph, flow::unlimited, [&](ShapePtr shape) {
    run_stage(*shape, kStageCandidates, interrupted, [&] { find_candidates_stage(*shape); });
    return shape;
  });

  // Waves of seeds (see the top of the file): keeps the maps of the wave that came back, then
  // sends the next wave's seeds, or the shape on to the embedding when no seed is left.
  SeedWavePlanner plan_seed_wave(
      graph, flow::unlimited, [&](ShapePtr shape, SeedWavePlanner::output_ports_type& out) {
        ShapeState& state = *shape;
        if (state.growing_started == Clock::time_point()) state.growing_started = Clock::now();
        try {
          if (!state.wave.empty()) {
            std::get<1>(out).try_put(
                WriterMessage{shape, WriterMessage::kGrownMaps, state.waves_done++, keep_new_maps(state)});
          }
          if (interrupted && interrupted->load()) state.fail(ShapeStatus::kCancelled, "interrupted");
          if (!state.failed() && state.coverage) choose_next_wave(state);
        } catch (const std::exception& e) {
          state.fail(ShapeStatus::kSolverFailed, state.job.name + ": region growing: " + e.what());
        }
        if (state.failed() || state.wave.empty()) {
          state.wave.clear();
          state.growers.reset();
          state.stage_seconds[kStageRegionGrowing] += seconds_since(state.growing_started);
          std::get<2>(out).try_put(shape);
          return;
        }
        state.wave_jobs_remaining = static_cast<int>(state.wave.size());
        for (int slot = 0; slot < static_cast<int>(state.wave.size()); ++slot)
          std::get<0>(out).try_put(SeedJob{shape, slot});
      });

  // Each seed is an independent job: grow its region (Eq. 2) and list its (epsilon, r)-pairs.
  SeedStage grow_regions(graph, flow::unlimited, [&](const SeedJob& job, SeedStage::output_ports_type& out) {
    ShapeState& shape = *job.shape;
    if (!shape.failed() && !(interrupted && interrupted->load())) {
      try {
        RegionGrowingSolver& solver = shape.growers->local();
        ShapeState::WaveSlot& slot = shape.wave[job.slot];
        slot.grown = solver.grow(slot.grown.seed);
        slot.pairs = solver.symmetric_pairs(slot.grown);
      } catch (const std::exception& e) {
        shape.fail(ShapeStatus::kSolverFailed, shape.job.name + ": region growing: " + e.what());
      }
    }
    if (--shape.wave_jobs_remaining == 0) std::get<0>(out).try_put(job.shape);  // the wave is grown
  });

  // Section 4.2: the symmetry-factored embedding of all pairs.
  ShapeStage embed_symmetries(graph, flow::unlimited, [&](ShapePtr shape) {
    run_stage(*shape, kStageEmbedding, interrupted, [&] { embed_symmetries_stage(*shape); });
    return shape;
  });

  FinishStage finish_shape(graph, flow::unlimited, [](ShapePtr shape) {
    return WriterMessage{shape, WriterMessage::kShapeFinished, -1, nullptr};
  });

  ResultWriter write_results(
      graph, flow::serial, [&](const WriterMessage& message, ResultWriter::output_ports_type& out) {
        ShapeState& shape = *message.shape;
        if (writer_state.closed.count(&shape)) return;  // a late block of a closed shape
        auto& slot = writer_state.open[&shape];
        const auto start = Clock::now();
        const bool finishing = message.kind == WriterMessage::kShapeFinished;
        if (finishing) shape.current_stage = kStageWrite;
        if (!shape.failed()) {
          try {
            ResultFileWriter& file = ensure_open(slot, shape);
            if (message.kind == WriterMessage::kGeodesicRows) slot.rows.ready.insert(message.block);
            if (message.kind == WriterMessage::kGrownMaps) slot.pending_maps[message.block] = message.maps;
            // Blocks go to the file in order, as soon as their predecessors are there; at the
            // end every block is computed, so the rest is written from memory.
            // Any later message means every row block is computed.
            const bool rows_complete = message.kind != WriterMessage::kGeodesicRows;
            while (slot.rows.next < shape.num_blocks && (rows_complete || slot.rows.ready.count(slot.rows.next))) {
              file.append_geodesic_block(shape.table, slot.rows.next);
              slot.rows.ready.erase(slot.rows.next++);
            }
            shape.table_entries = file.geodesic_entries();
            if (message.kind != WriterMessage::kGeodesicRows && !slot.discrete_started) {
              file.end_geodesics();
              write_slippage(file, shape);
              write_candidates(file, shape);
              slot.discrete_started = true;
            }
            // Waves reach the file in order (a wave's maps are sent before the next wave grows).
            for (auto next = slot.pending_maps.find(slot.next_wave); next != slot.pending_maps.end();
                 next = slot.pending_maps.find(slot.next_wave)) {
              write_grown_maps(file, shape, *next->second);
              slot.pending_maps.erase(next);
              ++slot.next_wave;
            }
            if (options.progress) {
              char line[256];
              std::snprintf(line, sizeof line, "rsym: %s: geodesic rows %lld/%zu, seeds %zu/%zu, maps %lld",
                            shape.job.name.c_str(), shape.rows_done.load(), shape.samples.sample_vertex.size(),
                            shape.next_seed, shape.seed_order.size(), shape.maps_found);
              options.progress->show(line);
            }
            if (finishing) {
              write_embedding(file, shape);
              write_timing(file, shape, seconds_since(start));
              file.commit();
            }
          } catch (const OutputException& e) {
            shape.fail(ShapeStatus::kOutputFailed, e.what());
          } catch (const std::exception& e) {
            shape.fail(ShapeStatus::kOutputFailed, shape.job.output_path + ": " + e.what());
          }
        }
        shape.stage_seconds[kStageWrite] += seconds_since(start);
        if (!finishing) return;
        if (slot.file && shape.failed()) slot.file->abandon();
        writer_state.open.erase(&shape);
        writer_state.closed.insert(&shape);
        shape.table = GeodesicTable();  // everything is in the file now
        shape.mark_done();
        if (options.on_shape_closed) options.on_shape_closed(shape);
        if (options.release_closed_shapes) shape.release_arrays();
        std::get<0>(out).try_put(flow::continue_msg());
      });

  // ---- edges, in data-flow order ----
  flow::make_edge(job_source, shape_limiter);
  flow::make_edge(shape_limiter, read_mesh);
  flow::make_edge(read_mesh, prepare_mesh);
  flow::make_edge(prepare_mesh, sample_vertices);
  flow::make_edge(sample_vertices, split_into_row_blocks);
  flow::make_edge(flow::output_port<0>(split_into_row_blocks), compute_geodesic_rows);
  flow::make_edge(flow::output_port<1>(split_into_row_blocks), split_into_disk_blocks);
  flow::make_edge(flow::output_port<0>(compute_geodesic_rows), write_results);
  flow::make_edge(flow::output_port<1>(compute_geodesic_rows), split_into_disk_blocks);
  flow::make_edge(flow::output_port<0>(split_into_disk_blocks), analyse_slippage);
  flow::make_edge(flow::output_port<1>(split_into_disk_blocks), find_candidates);
  flow::make_edge(flow::output_port<0>(analyse_slippage), find_candidates);
  flow::make_edge(find_candidates, plan_seed_wave);
  flow::make_edge(flow::output_port<0>(plan_seed_wave), grow_regions);
  flow::make_edge(flow::output_port<0>(grow_regions), plan_seed_wave);  // the wave loop
  flow::make_edge(flow::output_port<1>(plan_seed_wave), write_results);
  flow::make_edge(flow::output_port<2>(plan_seed_wave), embed_symmetries);
  flow::make_edge(embed_symmetries, finish_shape);
  flow::make_edge(finish_shape, write_results);
  flow::make_edge(flow::output_port<0>(write_results), shape_limiter.decrementer());

  job_source.activate();
  graph.wait_for_all();
  if (options.progress) options.progress->clear();
  return shapes;
}

}  // namespace rsym
