// The oneTBB flow graph that carries shapes through rsym's stages (engine/detect_graph.cpp
// reads top to bottom: node types, nodes by role, edges in data-flow order).
#pragma once

#include <atomic>
#include <functional>
#include <vector>

#include "engine/progress.h"
#include "engine/shape_state.h"

namespace rsym {

struct DetectGraphOptions {
  int max_shapes_in_flight = 2;                  // bounds memory however long the job list
  ProgressLine* progress = nullptr;              // optional terminal progress line
  const std::atomic<bool>* interrupted = nullptr;  // set by SIGINT/SIGTERM: shapes cancel
  bool print_warnings = true;                    // warnings go to stderr as they happen
  // Called from the serial writer node once per shape, after its file is committed (status
  // kDone) or abandoned (any failure), in the order shapes close. A batch appends its summary
  // record here, so a finished shape is on record before the next one closes. Must not throw.
  std::function<void(const ShapeState&)> on_shape_closed;
  // Called from the writer node once per scale written (every scale of a shape that has not
  // failed, the last one just before on_shape_closed), while the scale's arrays and counts are
  // still the shape's. Must not throw.
  std::function<void(const ShapeState&)> on_scale_written;
  // After on_shape_closed, free the shape's arrays (ShapeState::release_arrays), so memory
  // stays bounded by the shapes in flight however long the job list (rsym batch).
  bool release_closed_shapes = false;
};

// Runs every job through read -> prepare -> sample -> geodesic tables -> write and returns
// one state per job, in job order, with its status, error message, counts and stage times.
// A failing shape never stops the others; its output file is never left behind.
std::vector<ShapePtr> run_detect_graph(const std::vector<ShapeJob>& jobs,
                                       const DetectGraphOptions& options);

// The same on states made by the caller (one per job, status kRunning), who can then watch
// them while the graph runs (progress); returns `shapes`.
std::vector<ShapePtr> run_detect_graph(std::vector<ShapePtr> shapes, const DetectGraphOptions& options);

}  // namespace rsym
