// The detect flow graph.
//
//   job_source -> shape_limiter -> read_mesh -> prepare_mesh -> sample_vertices
//     -> split_into_row_blocks --(row blocks)--> compute_geodesic_rows --(blocks)--> write_results
//   write_results --(every row block in the file)--> split_into_disk_blocks
//     -> split_into_disk_blocks --(disk blocks)--> analyse_slippage
//   (under --max-samples the rows of every sample are computed, the kept samples' disks measured
//   on them, and the table restricted to the kept samples is written with the first later
//   message: compute_geodesic_rows then hands the shape to split_into_disk_blocks itself)
//     -> find_candidates -> plan_seed_wave --(seeds of one wave)--> grow_regions
//          grow_regions --(wave grown)--> plan_seed_wave --(the wave's new maps)--> write_results
//     -> assemble_symmetry_maps -> embed_symmetries -> finish_shape --(scale finished)--> write_results (after the last wave)
//   write_results --(shape closed)--> shape_limiter.decrementer()
//   write_results --(scale closed, more to run)--> begin_next_scale -> sample_vertices
// Several scales in one run (--radius-fraction 0.1,0.2,0.3) take the shape round this loop once
// per scale: each scale is sampled and run as a run at that r alone would be, into its own group
// of the one file; the writer sends the shape on only once the scale is written, so no stage of
// the next scale overwrites what the writer still reads.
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
// every shape in flight share the cores. The geodesic stage ends when its rows are in the file,
// so it contains the writer's compression of them at every thread count (rows written while
// other rows are computed). Every body catches its shape's failure and marks
// the shape, so one bad mesh never cancels the graph (an escaping exception would).
#include "engine/detect_graph.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <tuple>

#include <tbb/flow_graph.h>

#include "engine/detect_stages.h"
#include "engine/kernel_options.h"
#include "engine/result_stream.h"

namespace rsym {
namespace {

namespace flow = tbb::flow;
using Clock = DetectClock;

// A contiguous range of samples of one shape (geodesic rows, or slippage disks): the unit of
// parallel work inside a stage.
struct SampleBlock {
  ShapePtr shape;
  int block = 0;
  int begin = 0, end = 0;
};

// Splits `count` items (samples, seeds) of a shape into blocks of per_block on port 0, after setting the
// stage's block count and countdown and sizing the shape's block_seconds; a shape with nothing to
// compute (failed, or no samples) goes on port 1 straight to the next stage.
template <class Ports>
void emit_sample_blocks(const ShapePtr& shape, int count, int per_block, int& num_blocks,
                        std::atomic<int>& remaining, Ports& out) {
  per_block = std::max(1, per_block);
  num_blocks = shape->failed() ? 0 : (count + per_block - 1) / per_block;
  remaining = num_blocks;
  shape->block_seconds.assign(static_cast<std::size_t>(num_blocks), 0.0);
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

}  // namespace

std::vector<ShapePtr> run_detect_graph(const std::vector<ShapeJob>& jobs,
                                       const DetectGraphOptions& options) {
  std::vector<ShapePtr> shapes;
  for (const ShapeJob& job : jobs) shapes.push_back(std::make_shared<ShapeState>(job));
  return run_detect_graph(std::move(shapes), options);
}

std::vector<ShapePtr> run_detect_graph(std::vector<ShapePtr> shapes, const DetectGraphOptions& options) {
  const std::atomic<bool>* interrupted = options.interrupted;
  ResultStreams result_streams;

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
  using ResultWriter =
      flow::multifunction_node<WriterMessage, std::tuple<flow::continue_msg, ShapePtr, ShapePtr>>;  // closed, next scale, table written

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
        shape->progress.samples = num_rows;
        emit_sample_blocks(shape, num_rows, shape->job.parameters.rows_per_block, shape->num_blocks,
                           shape->blocks_remaining, out);
      });

  RowBlockStage compute_geodesic_rows(
      graph, flow::unlimited, [&](const SampleBlock& job, RowBlockStage::output_ports_type& out) {
        ShapeState& shape = *job.shape;
        const auto job_started = Clock::now();
        run_job(shape, kStageGeodesics, interrupted, [&] {
          compute_geodesic_block(shape.solvers->local(), shape.samples.sample_vertex,
                                 shape.samples.sample_of_vertex, job.block, shape.table);
          shape.rows_done += job.end - job.begin;
        });
        shape.block_seconds[static_cast<std::size_t>(job.block)] = seconds_since(job_started);
        // Rows stream to the file as they are done, unless a sample cap keeps a subset: the file
        // then gets the restricted table, written whole with the first later message.
        if (shape.samples.kept.empty())
          std::get<0>(out).try_put(WriterMessage{job.shape, WriterMessage::kGeodesicRows, job.block, nullptr});
        if (--shape.blocks_remaining == 0) {  // the shape's last block: tables complete
          shape.profile[kStageGeodesics].add_wave(shape.block_seconds);
          const auto link_started = Clock::now();
          run_job(shape, kStageGeodesics, interrupted, [&] { shape.table.link_reverse_directions(); });
          // A parallel loop over the blocks: recorded as a wave of equal jobs.
          shape.profile[kStageGeodesics].add_wave(
              std::vector<double>(shape.block_seconds.size(), seconds_since(link_started) / std::max<std::size_t>(1, shape.block_seconds.size())));
          shape.solvers.reset();
          if (shape.samples.kept.empty()) {
            std::get<0>(out).try_put(WriterMessage{job.shape, WriterMessage::kGeodesicsComputed, -1, nullptr});
          } else {
            shape.stage_seconds[kStageGeodesics] += seconds_since(shape.geodesics_started);
            std::get<1>(out).try_put(job.shape);
          }
        }
      });

  BlockSplitter split_into_disk_blocks(
      graph, flow::unlimited, [&](ShapePtr shape, BlockSplitter::output_ports_type& out) {
        int num_samples = 0;
        run_stage(*shape, kStageSlippage, interrupted, [&] {
          const DetectParameters& p = shape->job.parameters;
          // The disks of the kept samples only, measured on the rows of every sample at s.
          const std::vector<int>& kept = shape->samples.kept;
          num_samples = static_cast<int>(kept.empty() ? shape->samples.sample_vertex.size() : kept.size());
          const SlippageOptions slippage = slippage_options(p);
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
        const auto job_started = Clock::now();
        run_job(shape, kStageSlippage, interrupted, [&] {
          if (shape.samples.kept.empty())
            analyse_slippage_samples(shape.slippage_solvers->local(), shape.table, job.begin, job.end,
                                     shape.slippage);
          else
            analyse_slippage_samples(shape.slippage_solvers->local(), shape.table, shape.samples.kept, job.begin,
                                     job.end, shape.slippage);
          shape.progress.disks_done += job.end - job.begin;
        });
        shape.block_seconds[static_cast<std::size_t>(job.block)] = seconds_since(job_started);
        if (--shape.slippage_blocks_remaining == 0) {  // the shape's last disk block
          shape.profile[kStageSlippage].add_wave(shape.block_seconds);
          if (!shape.failed()) {
            const auto classify_started = Clock::now();
            run_stage(shape, kStageSlippage, interrupted, [&] { classify_slippage_stage(shape); });
            shape.profile[kStageSlippage].serial_seconds += seconds_since(classify_started);
          }
          shape.slippage_solvers.reset();
          shape.stage_seconds[kStageSlippage] += seconds_since(shape.slippage_started);
          std::get<0>(out).try_put(job.shape);
        }
      });

  // Section 4.1: candidate pairs and seeds, from the non-slippable samples.
  ShapeStage find_candidates(graph, flow::unlimited, [&](ShapePtr shape) {
    run_stage(*shape, kStageCandidates, interrupted, [&] { find_candidates_stage(*shape); });
    shape->progress.seeds = static_cast<long long>(shape->candidates.seeds.size());
    return shape;
  });

  // Waves of seeds (see the top of the file): keeps the maps of the wave that came back, then
  // sends the next wave's seeds, or the shape on to the embedding when no seed is left.
  SeedWavePlanner plan_seed_wave(
      graph, flow::unlimited, [&](ShapePtr shape, SeedWavePlanner::output_ports_type& out) {
        ShapeState& state = *shape;
        const auto planning_started = Clock::now();
        if (state.growing_started == Clock::time_point()) {
          state.growing_started = Clock::now();
          if (!state.failed()) state.current_stage = kStageRegionGrowing;
        }
        if (!state.wave.empty()) {
          std::vector<double> seconds;
          for (const ShapeState::WaveSlot& slot : state.wave) seconds.push_back(slot.seconds);
          state.profile[kStageRegionGrowing].add_wave(seconds);
          run_job(state, kStageRegionGrowing, nullptr, [&] {
            auto kept = keep_new_maps(state);
            state.progress.maps_kept += static_cast<long long>(kept->size());
            std::get<1>(out).try_put(WriterMessage{shape, WriterMessage::kGrownMaps, state.waves_done++, kept});
          });
        }
        run_job(state, kStageRegionGrowing, interrupted, [&] {
          if (state.coverage) choose_next_wave(state);
          state.progress.seeds_explained = state.seeds_explained;
        });
        state.profile[kStageRegionGrowing].serial_seconds += seconds_since(planning_started);
        if (state.failed() || state.wave.empty()) {
          state.progress.pairs = static_cast<long long>(state.symmetric_pairs.size());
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
    const auto job_started = Clock::now();
    run_job(shape, kStageRegionGrowing, interrupted, [&] {
      RegionGrowingSolver& solver = shape.growers->local();
      ShapeState::WaveSlot& slot = shape.wave[job.slot];
      slot.grown = solver.grow(slot.grown.seed);
      slot.pairs = solver.symmetric_pairs(slot.grown);
      ++shape.progress.seeds_grown;
      shape.progress.samples_grown += static_cast<long long>(slot.grown.region.size());
    });
    shape.wave[job.slot].seconds = seconds_since(job_started);
    if (--shape.wave_jobs_remaining == 0) std::get<0>(out).try_put(job.shape);  // the wave is grown
  });

  // The global symmetry maps: the kept partial maps merged, one map per symmetry.
  ShapeStage assemble_symmetry_maps(graph, flow::unlimited, [&](ShapePtr shape) {
    run_stage(*shape, kStageSymmetryMaps, interrupted, [&] { assemble_symmetry_maps_stage(*shape, interrupted); });
    return shape;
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
        const ResultStreams::Written written = result_streams.write(message);
        if (written == ResultStreams::Written::kNothingClosed) return;
        if (written == ResultStreams::Written::kTableClosed) {
          ShapeState& shape = *message.shape;
          shape.stage_seconds[kStageGeodesics] += seconds_since(shape.geodesics_started);
          std::get<2>(out).try_put(message.shape);
          return;
        }
        if (options.on_scale_written && !message.shape->failed()) options.on_scale_written(*message.shape);
        if (written == ResultStreams::Written::kScaleClosed) {
          std::get<1>(out).try_put(message.shape);
          return;
        }
        ShapeState& shape = *message.shape;
        shape.table = GeodesicTable();  // everything is in the file now
        shape.mark_done();
        if (options.on_shape_closed) options.on_shape_closed(shape);
        if (options.release_closed_shapes) shape.release_arrays();
        std::get<0>(out).try_put(flow::continue_msg());
      });

  // The next scale of a several-scale shape, once its previous one is in the file.
  ShapeStage begin_next_scale(graph, flow::unlimited, [](ShapePtr shape) {
    shape->begin_next_scale();
    return shape;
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
  flow::make_edge(flow::output_port<1>(compute_geodesic_rows), split_into_disk_blocks);  // under --max-samples
  flow::make_edge(flow::output_port<2>(write_results), split_into_disk_blocks);
  flow::make_edge(flow::output_port<0>(split_into_disk_blocks), analyse_slippage);
  flow::make_edge(flow::output_port<1>(split_into_disk_blocks), find_candidates);
  flow::make_edge(flow::output_port<0>(analyse_slippage), find_candidates);
  flow::make_edge(find_candidates, plan_seed_wave);
  flow::make_edge(flow::output_port<0>(plan_seed_wave), grow_regions);
  flow::make_edge(flow::output_port<0>(grow_regions), plan_seed_wave);  // the wave loop
  flow::make_edge(flow::output_port<1>(plan_seed_wave), write_results);
  flow::make_edge(flow::output_port<2>(plan_seed_wave), assemble_symmetry_maps);
  flow::make_edge(assemble_symmetry_maps, embed_symmetries);
  flow::make_edge(embed_symmetries, finish_shape);
  flow::make_edge(finish_shape, write_results);
  flow::make_edge(flow::output_port<0>(write_results), shape_limiter.decrementer());
  flow::make_edge(flow::output_port<1>(write_results), begin_next_scale);  // the scale loop
  flow::make_edge(begin_next_scale, sample_vertices);

  job_source.activate();
  graph.wait_for_all();
  if (options.progress) options.progress->clear();
  return shapes;
}

}  // namespace rsym
