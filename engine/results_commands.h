// Sub-commands that work on a finished results file: `rsym reclassify` (the paper's
// interactive slippage threshold, Section 5.1) and `rsym export` (per-vertex colours as PLY).
#pragma once

#include <string>

namespace rsym {

// Relabels every sample from the stored eigenvalues with a new threshold (no recomputation),
// rewriting /slippage/slippability and its threshold attributes in place. Prints the class
// histogram. Returns an exit code (engine/exit_codes.h); errors go to stderr as one line.
int run_reclassify(const std::string& results_path, double threshold);

// Writes a PLY of the processed mesh whose vertex colours show `field`; each vertex takes its
// nearest sample's value. field "slippability": white 0, red 1, green 2, blue 3 (the paper's
// scheme). Returns an exit code.
// field "sfe": the SFE distance from the sample owning processed-mesh vertex from_vertex, blue
// (small) to red (the median distance and beyond, kDefaultSfeClipQuantile), as `rsym render
// --field sfe`.
int run_export(const std::string& results_path, const std::string& field, int from_vertex,
               const std::string& ply_path);

}  // namespace rsym
