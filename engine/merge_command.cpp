#include "engine/merge_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/batch_results.h"
#include "engine/cli_help.h"
#include "engine/exit_codes.h"
#include "engine/interrupt.h"
#include "kernels/errors.h"

namespace rsym {
namespace {

namespace fs = std::filesystem;

bool is_shard_summary(const std::string& name) {
  return name.rfind("summary.shard-", 0) == 0 && name.size() > 7 &&
         name.compare(name.size() - 7, 7, ".ndjson") == 0;
}

}  // namespace

void add_merge_command(CLI::App& app, MergeCommand& merge) {
  CLI::App* command = app.add_subcommand(
      "merge", "Combine the shard summaries and results files of RESULTS/ into summary.ndjson and index.h5");
  command->add_option("results", merge.results_dir, "results directory of rsym batch")->required();
  command->add_flag("-q,--quiet", merge.quiet, "no final line");
  set_help_examples(*command, {{"rsym merge RES", "after every rsym batch ... --shard K/N has finished"}});
  merge.command = command;
}

int run_merge_command(MergeCommand& merge) {
  const fs::path results(merge.results_dir);
  install_exit_on_interrupt((results / summary_file_name(0, 0)).string());
  std::error_code error;
  if (!fs::is_directory(results, error)) {
    std::fprintf(stderr, "rsym: error: %s: not a directory\n", merge.results_dir.c_str());
    return kExitInvalidInput;
  }
  // summary.ndjson first, then the shards by name; latest_record_per_shape() keeps the
  // newest record of each shape whatever file it came from.
  std::vector<std::string> summaries;
  const fs::path main_summary = results / summary_file_name(0, 0);
  if (fs::exists(main_summary, error)) summaries.push_back(main_summary.string());
  std::vector<std::string> shards;
  std::vector<std::string> shape_files;
  for (const fs::directory_entry& entry : fs::directory_iterator(results, error)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && is_shard_summary(name)) shards.push_back(entry.path().string());
    if (!entry.is_directory()) continue;
    for (const fs::directory_entry& file : fs::directory_iterator(entry.path(), error))
      if (file.is_regular_file() && file.path().extension() == ".h5") shape_files.push_back(file.path().string());
  }
  std::sort(shards.begin(), shards.end());
  std::sort(shape_files.begin(), shape_files.end());
  summaries.insert(summaries.end(), shards.begin(), shards.end());

  std::vector<SummaryLine> records;
  try {
    for (const std::string& path : summaries) {
      const std::vector<SummaryLine> lines = read_summary_file(path);
      records.insert(records.end(), lines.begin(), lines.end());
    }
  } catch (const InvalidInputException& e) {
    std::fprintf(stderr, "rsym: error: %s\n", e.what());
    return kExitInvalidInput;
  }
  records = latest_record_per_shape(records);

  // A results file without any record (its summary lost): summarize the file itself.
  std::set<std::string> recorded;
  for (const SummaryLine& record : records) recorded.insert(record.key.key());
  int recovered = 0;
  for (const std::string& path : shape_files) {
    const fs::path file(path);
    const SummaryContext context{file.parent_path().filename().string(), file.stem().string(), "",
                                 shape_output_relative(file.parent_path().filename().string(), file.stem().string())};
    if (recorded.count(context.set + "/" + context.shape)) continue;
    try {
      const std::string json = summary_record_from_file(path, context);
      records.push_back({*parse_summary_key(json), json});
      ++recovered;
    } catch (const InvalidInputException& e) {
      std::fprintf(stderr, "rsym: warning: %s (not merged)\n", e.what());
    }
  }

  int links = 0;
  try {
    write_summary_file(main_summary.string(), records);
    links = write_results_index(results.string(), records);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "rsym: error: %s\n", e.what());
    return kExitOutputFailed;
  }
  const long not_done = std::count_if(records.begin(), records.end(), [](const SummaryLine& record) {
    return record.key.status != status_name(ShapeStatus::kDone) && record.key.status != kStatusSkippedResume;
  });
  if (!merge.quiet) {
    std::printf("rsym merge: %zu summary file(s), %zu shapes (%ld not done, %d recovered from files); "
                "%s, %s (%d shapes)\n",
                summaries.size(), records.size(), not_done, recovered, main_summary.c_str(),
                (results / kIndexFileName).c_str(), links);
  }
  return not_done > 0 ? kExitSomeShapesFailed : kExitSuccess;
}

}  // namespace rsym
