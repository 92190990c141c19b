// One line of RESULTS/summary.ndjson (docs/BATCH.md): the record of one shape of a batch, as
// a single-line JSON object. Everything a record says about a shape is decided here, so a new
// stage (engine/shape_state.h kNumStages) or count appears in every record at once.
#pragma once

#include <optional>
#include <string>

#include "engine/shape_state.h"

namespace rsym {

// What the record says beyond the shape's own state.
struct SummaryContext {
  std::string set, shape;  // manifest names
  std::string mesh_path;   // as written in the manifest
  std::string output;      // results file relative to RESULTS/, e.g. "scape/mesh000.h5"
};

// "done", "invalid_input", "output_failed", "solver_failed", "cancelled" ("running" for a
// shape that never closed).
const char* status_name(ShapeStatus status);
constexpr const char* kStatusSkippedResume = "skipped_resume";

// The record of a shape closed by the detect graph (call before its arrays are released):
// set, shape, status, finished_utc, mesh, output (null unless done), error (null when
// none), input_sha256, parameters (object), seconds per stage and total, counts
// (input_vertices, vertices, faces, samples, table_entries, slippability [4 class counts]),
// warnings, peak_rss_mb (of the whole process so far). No trailing newline.
// With several scales (DetectParameters::radius_fractions): parameters and counts are scale 0's,
// and "scales" lists every scale's radius_fraction and counts; `scale_counts` holds
// scale_counts_json of each scale written (empty: the shape's counts as they are now).
std::string summary_record_json(const ShapeState& shape, const SummaryContext& context,
                                const std::vector<std::string>& scale_counts = {});

// The "counts" object of the shape's scale in progress (call once the scale is written).
std::string scale_counts_json(const ShapeState& shape);

// The record of a shape whose results file already exists (resume, merge): status
// skipped_resume, counts, input_sha256 and parameters read from the file, finished_utc its
// created_utc, seconds null. Throws InvalidInputException when the file cannot be read.
std::string summary_record_from_file(const std::string& results_file, const SummaryContext& context);

// The identifying fields of a record line, or nothing when the line is not a complete record
// (a partial last line left by kill -9, garbage). Only reads lines written by the functions above.
struct SummaryKey {
  std::string set, shape, status, finished_utc;
  std::string key() const { return set + "/" + shape; }
};
std::optional<SummaryKey> parse_summary_key(const std::string& line);

}  // namespace rsym
