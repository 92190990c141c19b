// `rsym merge RESULTS/`: after sharded batch runs (rsym batch --shard K/N), combines every
// summary of RESULTS/ and the results files present into RESULTS/summary.ndjson (one record
// per shape) and RESULTS/index.h5 (docs/BATCH.md).
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace rsym {

struct MergeCommand {
  std::string results_dir;
  bool quiet = false;
  CLI::App* command = nullptr;
};

void add_merge_command(CLI::App& app, MergeCommand& merge);

// Returns 0 when every merged shape is done, 6 when some shape's latest record is a failure,
// 3 when RESULTS/ does not exist, 4 when the summary or index cannot be written.
int run_merge_command(MergeCommand& merge);

}  // namespace rsym
