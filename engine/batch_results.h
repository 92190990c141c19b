// The RESULTS/ directory of `rsym batch` and `rsym merge` (docs/BATCH.md):
//   RESULTS/<set>/<shape>.h5                  one results file per shape (docs/FORMAT.md)
//   RESULTS/summary.ndjson                    one record per shape (engine/batch_summary.h)
//   RESULTS/summary.shard-K-of-N.ndjson       the same, written by `rsym batch --shard K/N`
//   RESULTS/index.h5                          external links /<set>/<shape> (io/index_file.h)
#pragma once

#include <string>
#include <vector>

#include "engine/batch_summary.h"

namespace rsym {

std::string shape_output_relative(const std::string& set, const std::string& shape);  // "set/shape.h5"
std::string summary_file_name(int shard, int num_shards);  // num_shards 0: "summary.ndjson"
constexpr const char* kIndexFileName = "index.h5";

// A complete record line of a summary file, with its identifying fields.
struct SummaryLine {
  SummaryKey key;
  std::string json;
};

// The complete records of a summary file in file order; a missing file gives none, and
// incomplete lines (a kill -9 in the middle of a write) are dropped. Throws
// InvalidInputException when the file exists but cannot be read.
std::vector<SummaryLine> read_summary_file(const std::string& path);

// Replaces `path` by these records (written to a temporary, then renamed). Throws OutputException.
void write_summary_file(const std::string& path, const std::vector<SummaryLine>& records);

// Appends records to a summary file, each with one write(2) on an O_APPEND descriptor, so a
// record is on disk as soon as append() returns and a kill -9 can cut at most the last line.
class SummaryAppender {
 public:
  explicit SummaryAppender(const std::string& path);  // throws OutputException
  ~SummaryAppender();
  SummaryAppender(const SummaryAppender&) = delete;
  SummaryAppender& operator=(const SummaryAppender&) = delete;
  void append(const std::string& record_json);  // adds the newline; throws OutputException

 private:
  std::string path_;
  int fd_ = -1;
};

// The latest record of each shape (by finished_utc; on a tie the later in `records`), in
// order of first appearance.
std::vector<SummaryLine> latest_record_per_shape(const std::vector<SummaryLine>& records);

// Writes RESULTS/index.h5 linking every shape whose record is done or skipped_resume and whose
// file exists (sorted by set, then shape). Returns the number of links. Throws OutputException.
int write_results_index(const std::string& results_dir, const std::vector<SummaryLine>& records);

}  // namespace rsym
