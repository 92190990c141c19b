// The detect flow graph.
//
//   job_source -> shape_limiter -> read_mesh -> prepare_mesh -> sample_vertices
//     -> split_into_row_blocks --(row blocks)--> compute_geodesic_rows --(blocks)--> write_results
//     -> split_into_disk_blocks --(disk blocks)--> analyse_slippage       (after the last row block)
//     -> finish_shape --(shape finished)--> write_results                (after the last disk block)
//   write_results --(shape closed)--> shape_limiter.decrementer()
// A splitter whose shape has nothing to compute (it failed, or has no samples) hands the shape
// straight to the next splitter or to finish_shape.
//
// I/O nodes (read_mesh, write_results) are serial: HDF5 is not thread-safe and parallel
// reads only thrash the disk. Compute nodes are unlimited: the per-sample geodesic rows of
// every shape in flight share the cores. Every body catches its shape's failure and marks
// the shape, so one bad mesh never cancels the graph (an escaping exception would).
#include "engine/detect_graph.h"

#include <chrono>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include <tbb/flow_graph.h>

#include "io/mesh_reader.h"
#include "io/result_file.h"
#include "io/sha256.h"
#include "kernels/errors.h"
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

// Splits `count` samples of a shape into blocks of rows_per_block on port 0, after setting the
// stage's block count and countdown; a shape with nothing to compute (failed, or no samples)
// goes on port 1 straight to the next stage.
template <class Ports>
void emit_sample_blocks(const ShapePtr& shape, int count, int& num_blocks, std::atomic<int>& remaining,
                        Ports& out) {
  const int per_block = std::max(1, shape->job.parameters.rows_per_block);
  num_blocks = shape->failed() ? 0 : (count + per_block - 1) / per_block;
  remaining = num_blocks;
  if (num_blocks == 0) {
    std::get<1>(out).try_put(shape);
    return;
  }
  for (int b = 0; b < num_blocks; ++b)
    std::get<0>(out).try_put(SampleBlock{shape, b, b * per_block, std::min(count, (b + 1) * per_block)});
}

// To the writer: block >= 0 says rows of that block are ready; kShapeFinished closes the shape.
struct WriterMessage {
  static constexpr int kShapeFinished = -1;
  ShapePtr shape;
  int block = kShapeFinished;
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
  struct OpenFile {
    std::unique_ptr<ResultFileWriter> file;
    std::set<int> ready_blocks;
    int next_block = 0;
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

void write_block(ResultFileWriter& file, ShapeState& shape, int block) {
  const int rows_per_block = shape.job.parameters.rows_per_block;
  const int begin = block * rows_per_block;
  const int end = std::min<int>(begin + rows_per_block, static_cast<int>(shape.rows.size()));
  file.append_geodesic_rows(shape.rows.data() + begin, end - begin);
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
          shape->rows.resize(num_rows);
          shape->solvers = std::make_unique<tbb::enumerable_thread_specific<LocalGeodesicSolver>>(
              [mesh = shape->halfedge.get()] { return LocalGeodesicSolver(*mesh); });
        });
        shape->geodesics_started = Clock::now();
        emit_sample_blocks(shape, num_rows, shape->num_blocks, shape->blocks_remaining, out);
      });

  RowBlockStage compute_geodesic_rows(
      graph, flow::unlimited, [&](const SampleBlock& job, RowBlockStage::output_ports_type& out) {
        ShapeState& shape = *job.shape;
        if (!shape.failed() && !(interrupted && interrupted->load())) {
          try {
            LocalGeodesicSolver& solver = shape.solvers->local();
            const double max_distance = shape.job.parameters.table_radius();
            for (int row = job.begin; row < job.end; ++row) {
              compute_geodesic_row(solver, shape.samples.sample_vertex, shape.samples.sample_of_vertex,
                                   row, max_distance, shape.rows[row]);
            }
            shape.rows_done += job.end - job.begin;
          } catch (const std::exception& e) {
            shape.fail(ShapeStatus::kSolverFailed, shape.job.name + ": geodesic tables: " + e.what());
          }
        } else if (!shape.failed()) {
          shape.fail(ShapeStatus::kCancelled, "interrupted");
        }
        std::get<0>(out).try_put(WriterMessage{job.shape, job.block});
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
          shape->slippage.eigenvalues.setConstant(num_samples, p.slippage_eigenvalues,
                                                  std::numeric_limits<double>::quiet_NaN());
          shape->slippage.mean_eigenvalue.assign(num_samples, 0.0);
          shape->slippage.disk_size.assign(num_samples, 0);
          shape->slippage.skipped_pairs.assign(num_samples, 0);
          shape->slippage_solvers =
              std::make_unique<tbb::enumerable_thread_specific<SlippageSolver>>(slippage);
        });
        shape->slippage_started = Clock::now();
        emit_sample_blocks(shape, num_samples, shape->num_slippage_blocks,
                           shape->slippage_blocks_remaining, out);
      });

  // Section 3: the spectrum of the stretch Hessian (Eq. 9) of every sample's r-disk.
  DiskBlockStage analyse_slippage(
      graph, flow::unlimited, [&](const SampleBlock& job, DiskBlockStage::output_ports_type& out) {
        ShapeState& shape = *job.shape;
        if (!shape.failed() && !(interrupted && interrupted->load())) {
          try {
            SlippageSolver& solver = shape.slippage_solvers->local();
            SlippageResult& result = shape.slippage;
            std::vector<double> eigenvalues(result.eigenvalues.cols());
            for (int sample = job.begin; sample < job.end; ++sample) {
              solver.solve(shape.rows, sample, eigenvalues.data());
              result.eigenvalues.row(sample) =
                  Eigen::Map<const Eigen::RowVectorXd>(eigenvalues.data(), eigenvalues.size());
              result.mean_eigenvalue[sample] = solver.mean_eigenvalue();
              result.disk_size[sample] = static_cast<int>(solver.disk().size());
              result.skipped_pairs[sample] = solver.skipped_pairs();
            }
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

  // Later stages (discrete symmetries) slot in between slippage and this node.
  FinishStage finish_shape(graph, flow::unlimited, [](ShapePtr shape) {
    return WriterMessage{shape, WriterMessage::kShapeFinished};
  });

  ResultWriter write_results(
      graph, flow::serial, [&](const WriterMessage& message, ResultWriter::output_ports_type& out) {
        ShapeState& shape = *message.shape;
        if (writer_state.closed.count(&shape)) return;  // a late block of a closed shape
        auto& slot = writer_state.open[&shape];
        const auto start = Clock::now();
        const bool finishing = message.block == WriterMessage::kShapeFinished;
        if (finishing) shape.current_stage = kStageWrite;
        if (!shape.failed()) {
          try {
            ResultFileWriter& file = ensure_open(slot, shape);
            if (!finishing) slot.ready_blocks.insert(message.block);
            // Blocks go to the file in row order, as soon as their predecessors are there;
            // at the end every block is computed, so the rest is written from memory.
            while (slot.next_block < shape.num_blocks &&
                   (finishing || slot.ready_blocks.count(slot.next_block))) {
              write_block(file, shape, slot.next_block);
              slot.ready_blocks.erase(slot.next_block++);
            }
            shape.table_entries = file.geodesic_entries();
            if (options.progress) {
              char line[256];
              std::snprintf(line, sizeof line, "rsym: %s: geodesic tables %lld/%zu rows",
                            shape.job.name.c_str(), shape.rows_done.load(), shape.rows.size());
              options.progress->show(line);
            }
            if (finishing) {
              file.end_geodesics();
              write_slippage(file, shape);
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
        shape.rows = std::vector<GeodesicRow>();  // later stages have what they need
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
  flow::make_edge(flow::output_port<1>(split_into_disk_blocks), finish_shape);
  flow::make_edge(flow::output_port<0>(analyse_slippage), finish_shape);
  flow::make_edge(finish_shape, write_results);
  flow::make_edge(flow::output_port<0>(write_results), shape_limiter.decrementer());

  job_source.activate();
  graph.wait_for_all();
  if (options.progress) options.progress->clear();
  return shapes;
}

}  // namespace rsym
