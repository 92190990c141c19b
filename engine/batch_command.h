// `rsym batch datasets.txt -o RESULTS/`: every shape of a dataset manifest through one detect
// graph (engine/detect_graph.h), a results file per shape, a summary record per shape as it
// finishes, an index of all of them. Usage, file layout, resume rules, sharding and exit
// codes: docs/BATCH.md.
#pragma once

#include <string>

#include "engine/dataset_manifest.h"
#include "engine/detect_parameters.h"
#include "engine/shape_state.h"

namespace CLI {
class App;
}

namespace rsym {

struct BatchCommand {
  std::string manifest_path;   // datasets.txt
  std::string results_dir;     // -o RESULTS/
  std::string data_root;       // empty: default_data_root(manifest_path)
  std::string only;            // glob (fnmatch) on "set/shape"; empty: every shape
  std::string shard;           // "K/N", 0 <= K < N; empty: no sharding
  int threads = 0;             // 0: all cores
  int shapes_in_flight = 2;    // shapes read and held at once (memory bound)
  bool resume = false;         // skip shapes whose results file is up to date
  bool quiet = false;          // no header, progress or final line (errors still printed)
  DetectParameters parameters; // defaults; manifest key=value pairs override per shape
  CLI::App* command = nullptr;
};

// The detect job of one manifest entry: named by its key ("set/shape"), its mesh resolved
// against `data_root`, the entry's parameter overrides applied to `base`, results written to
// `output_path` (with `command_line` stored in the file). Shared by `rsym batch` and
// bench/bench_batch_scaling.cpp.
ShapeJob manifest_shape_job(const ManifestEntry& entry, const std::string& data_root,
                            const DetectParameters& base, const std::string& output_path,
                            const std::string& command_line);

// Registers the `batch` subcommand on `app`, bound to `batch` (which must outlive parsing).
void add_batch_command(CLI::App& app, BatchCommand& batch);

// Runs a parsed batch command; `command_line` is stored in every results file. Returns an exit
// code (engine/exit_codes.h): 0 every selected shape done or up to date, 6 some shape failed
// or was cancelled, 3 bad manifest, 4 RESULTS/ not writable, 130 interrupted.
int run_batch_command(BatchCommand& batch, const std::string& command_line);

}  // namespace rsym
