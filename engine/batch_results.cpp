#include "engine/batch_results.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include <fcntl.h>
#include <unistd.h>

#include "io/index_file.h"
#include "io/output_file.h"
#include "kernels/errors.h"

namespace rsym {

namespace fs = std::filesystem;

std::string shape_output_relative(const std::string& set, const std::string& shape) {
  return set + "/" + shape + ".h5";
}

std::string summary_file_name(int shard, int num_shards) {
  if (num_shards == 0) return "summary.ndjson";
  return "summary.shard-" + std::to_string(shard) + "-of-" + std::to_string(num_shards) + ".ndjson";
}

std::vector<SummaryLine> read_summary_file(const std::string& path) {
  std::vector<SummaryLine> records;
  std::error_code error;
  if (!fs::exists(path, error)) return records;
  std::ifstream in(path);
  if (!in) throw InvalidInputException(path + ": cannot read (" + std::strerror(errno) + ")");
  for (std::string line; std::getline(in, line);) {
    if (std::optional<SummaryKey> key = parse_summary_key(line)) records.push_back({*key, line});
  }
  return records;
}

void write_summary_file(const std::string& path, const std::vector<SummaryLine>& records) {
  TemporaryOutput tmp(path);
  {
    std::ofstream out(tmp.path(), std::ios::trunc);
    for (const SummaryLine& record : records) out << record.json << '\n';
    out.flush();
    if (!out) throw OutputException(path + ": cannot write " + tmp.path());
  }
  tmp.commit();
}

SummaryAppender::SummaryAppender(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputException(path + ": cannot open for appending (" + std::strerror(errno) + ")");
}

SummaryAppender::~SummaryAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void SummaryAppender::append(const std::string& record_json) {
  const std::string line = record_json + "\n";
  const ssize_t written = ::write(fd_, line.data(), line.size());
  if (written != static_cast<ssize_t>(line.size()))
    throw OutputException(path_ + ": cannot append a record (" +
                          (written < 0 ? std::strerror(errno) : "short write") + ")");
}

std::vector<SummaryLine> latest_record_per_shape(const std::vector<SummaryLine>& records) {
  std::map<std::string, std::size_t> slot;  // shape key -> index in `latest`
  std::vector<SummaryLine> latest;
  for (const SummaryLine& record : records) {
    const auto [it, inserted] = slot.emplace(record.key.key(), latest.size());
    if (inserted) latest.push_back(record);
    else if (record.key.finished_utc >= latest[it->second].key.finished_utc) latest[it->second] = record;
  }
  return latest;
}

int write_results_index(const std::string& results_dir, const std::vector<SummaryLine>& records) {
  std::vector<IndexLink> links;
  for (const SummaryLine& record : latest_record_per_shape(records)) {
    const SummaryKey& key = record.key;
    if (key.status != status_name(ShapeStatus::kDone) && key.status != kStatusSkippedResume) continue;
    const std::string relative = shape_output_relative(key.set, key.shape);
    std::error_code error;
    if (!fs::exists(fs::path(results_dir) / relative, error)) continue;
    links.push_back({key.set, key.shape, relative});
  }
  std::sort(links.begin(), links.end(), [](const IndexLink& a, const IndexLink& b) {
    return std::tie(a.set, a.shape) < std::tie(b.set, b.shape);
  });
  write_index_file((fs::path(results_dir) / kIndexFileName).string(), links, RSYM_VERSION);
  return static_cast<int>(links.size());
}

}  // namespace rsym
