// The stage bodies of the detect graph (engine/detect_graph.cpp), one function per stage, and
// the runner that turns a body's exception into the shape's status. Each body works on one
// shape and writes only that stage's fields of it (engine/shape_state.h).
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "engine/detect_graph.h"
#include "engine/shape_state.h"
#include "kernels/errors.h"

namespace rsym {

using DetectClock = std::chrono::steady_clock;

inline double seconds_since(DetectClock::time_point start) {
  return std::chrono::duration<double>(DetectClock::now() - start).count();
}

// Records the exception being handled as the shape's failure in `stage`: invalid input and
// output failures keep their own one-line message (it names the file); anything else is a
// solver failure named by shape and stage.
void fail_from_current_exception(ShapeState& shape, int stage);

// Runs one job of a stage (the stage itself, a block of it, or a seed) unless the shape has
// failed; an interrupted run cancels the shape instead. Exceptions never escape into the graph.
template <class Body>
void run_job(ShapeState& shape, int stage, const std::atomic<bool>* interrupted, Body&& body) {
  if (shape.failed()) return;
  if (interrupted && interrupted->load()) {
    shape.fail(ShapeStatus::kCancelled, "interrupted");
    return;
  }
  try {
    body();
  } catch (...) {
    fail_from_current_exception(shape, stage);
  }
}

// run_job for a stage that runs as one call, adding its wall time to the shape's stage time.
// (A stage split into parallel jobs times itself from its first job to its last.)
template <class Body>
void run_stage(ShapeState& shape, int stage, const std::atomic<bool>* interrupted, Body&& body) {
  if (shape.failed()) return;
  shape.current_stage = stage;
  const auto start = DetectClock::now();
  run_job(shape, stage, interrupted, body);
  shape.stage_seconds[stage] += seconds_since(start);
}

// Records a warning and prints it unless the options silence warnings.
void warn(ShapeState& shape, const DetectGraphOptions& options, const std::string& message);

// read_mesh: the input file, or a generated shape for "builtin:NAME".
void read_mesh_stage(ShapeState& shape);
// prepare_mesh: scaled to the target area (and remeshed), with the vertex maps to the input.
void prepare_mesh_stage(ShapeState& shape, const DetectGraphOptions& options);
// sample_vertices: Poisson-disk samples s apart.
void sample_vertices_stage(ShapeState& shape, const DetectGraphOptions& options);
// analyse_slippage, after the shape's last disk block (Section 3.3): the threshold in force, the
// kept samples and their table under a sample cap, epsilon from the samples' actual spacing,
// the classes.
void classify_slippage_stage(ShapeState& shape);
// find_candidates (Section 4.1): sources, targets, pruned pairs and seeds; sets up the growth.
void find_candidates_stage(ShapeState& shape);
// After a wave has grown: its maps in seed order, each kept unless a map kept before it
// explains its seed. Returns the kept maps (for the writer).
std::shared_ptr<const std::vector<GrownMap>> keep_new_maps(ShapeState& shape);
// The next wave: up to seeds_per_wave seeds, in seed order, that no kept map explains.
void choose_next_wave(ShapeState& shape);
// assemble_symmetry_maps: the global symmetry maps of the kept partial maps, on the input
// mesh's vertex ids (kernels/symmetry_maps.h). Stops between regrowth waves once *interrupted
// (when given) is set; the shape is then dropped at the next stage.
void assemble_symmetry_maps_stage(ShapeState& shape, const std::atomic<bool>* interrupted = nullptr);
// embed_symmetries (Section 4.2): the symmetry-factored embedding of every kept pair.
void embed_symmetries_stage(ShapeState& shape);

}  // namespace rsym
