// One function per fuzz target: what the target does with one input. Shared by the libFuzzer
// entry points (fuzz_<target>.cpp) and by tests/io/test_fuzz_regressions.cpp, which replays
// the inputs under tests/fuzz/regressions/<target>/ through the same function.
//
// Each function hands the input to one reader. The reader rejecting it with
// InvalidInputException is the expected outcome for most inputs and is swallowed; any other
// exception escapes (libFuzzer reports it as a crash, the regression test fails).
#pragma once

#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "engine/dataset_manifest.h"
#include "io/mesh_format_readers.h"
#include "io/mesh_reader_common.h"
#include "io/result_reader.h"
#include "io/symmetry_truth.h"
#include "kernels/errors.h"

namespace rsym::fuzz {

// Runs `action`, swallowing InvalidInputException.
template <typename Action>
void rejecting_is_fine(Action action) {
  try {
    action();
  } catch (const InvalidInputException&) {
  }
}

// A private file (in TMPDIR, else /tmp) rewritten with each input, for readers that open a
// path. Removed when destroyed.
class ScratchFile {
 public:
  explicit ScratchFile(const char* suffix) {
    const char* dir = std::getenv("TMPDIR");
    path_ = std::string(dir && *dir ? dir : "/tmp") + "/rsym-fuzz-" + std::to_string(getpid()) + suffix;
  }
  ~ScratchFile() { std::remove(path_.c_str()); }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  // Writes `data` as the whole file; returns its path.
  const std::string& write(std::string_view data) {
    std::FILE* file = std::fopen(path_.c_str(), "wb");
    if (!file) throw std::runtime_error("cannot write " + path_);
    const bool ok = std::fwrite(data.data(), 1, data.size(), file) == data.size();
    if (std::fclose(file) != 0 || !ok) throw std::runtime_error("cannot write " + path_);
    return path_;
  }

 private:
  std::string path_;
};

// fuzz_off, fuzz_obj, fuzz_ply (ASCII and both binary byte orders), fuzz_stl_ascii,
// fuzz_stl_binary: one format reader of io/mesh_format_readers.h on the bytes, as read_mesh()
// would call it on a file of that content.
template <typename Reader>
void read_mesh_bytes(Reader reader, std::string_view data) {
  static const std::string path = "fuzz-input";
  const mesh_reading::ErrorReporter errors(path);
  rejecting_is_fine([&] { (void)reader(data, errors); });
}

// fuzz_manifest: the bytes as a datasets manifest, then what `rsym batch` does with its
// entries (selection, parameter overrides, data paths).
inline void read_manifest_bytes(std::string_view data) {
  static ScratchFile file(".txt");
  rejecting_is_fine([&] {
    const DatasetManifest manifest = read_dataset_manifest(file.write(data));
    const DetectParameters base;
    for (const ManifestEntry* entry : select_manifest_entries(manifest, "*")) {
      (void)entry_parameters(*entry, base);
      (void)resolve_data_path(manifest.default_data_root, entry->mesh_path);
    }
  });
}

// fuzz_symmetry_truth: the first byte picks the format (byte % 3: tosca-sym, landmark-orbits,
// involution) and the input mesh's vertex count (1 + byte / 3, so 1 to 86); the rest is the
// truth files, separated by lines "----" (files beyond the format's count are left out,
// missing ones are empty).
inline void read_symmetry_truth_bytes(std::string_view data) {
  static const std::array<const char*, 3> formats = {"tosca-sym", "landmark-orbits", "involution"};
  static std::array<ScratchFile, 2> files = {ScratchFile(".truth0"), ScratchFile(".truth1")};
  if (data.empty()) return;
  const auto selector = static_cast<unsigned char>(data[0]);
  const std::string format = formats[selector % 3];
  const long vertices = 1 + selector / 3;
  std::string_view rest = data.substr(1);
  const std::string_view separator = "\n----\n";
  std::vector<std::string> paths;
  for (int i = 0; i < symmetry_truth_file_count(format); ++i) {
    const std::size_t end = rest.find(separator);
    paths.push_back(files[i].write(rest.substr(0, end)));
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + separator.size());
  }
  rejecting_is_fine([&] { (void)read_symmetry_truth(format, paths, vertices); });
}

// fuzz_result_reader: the bytes as a results file. Every accessor is called on its own, so
// that one group's rejection does not keep the others from being read.
inline void read_result_bytes(std::string_view data) {
  static ScratchFile file(".h5");
  const std::string& path = file.write(data);
  rejecting_is_fine([&] {
    const ResultFileReader reader(path);
    rejecting_is_fine([&] { (void)reader.format_version(); });
    rejecting_is_fine([&] { (void)reader.header(); });
    rejecting_is_fine([&] { (void)reader.sizes(); });
    rejecting_is_fine([&] { (void)reader.mesh(); });
    rejecting_is_fine([&] { (void)reader.samples(); });
    rejecting_is_fine([&] { (void)reader.geodesics(); });
    rejecting_is_fine([&] { (void)reader.slippage(); });
    rejecting_is_fine([&] { if (reader.has_discrete()) (void)reader.discrete(); });
    rejecting_is_fine([&] { (void)reader.discrete_count("pairs"); });
    rejecting_is_fine([&] { if (reader.has_embedding()) (void)reader.embedding(); });
    rejecting_is_fine([&] { (void)reader.stage_seconds({"read", "slippage"}); });
  });
}

// The function of the target named `target` ("fuzz_off", ...); false for an unknown name.
inline bool run_target(const std::string& target, std::string_view data) {
  using namespace mesh_reading;
  if (target == "fuzz_off") read_mesh_bytes(&read_off, data);
  else if (target == "fuzz_obj") read_mesh_bytes(&read_obj, data);
  else if (target == "fuzz_ply") read_mesh_bytes(&read_ply, data);
  else if (target == "fuzz_stl_ascii") read_mesh_bytes(&read_stl_ascii, data);
  else if (target == "fuzz_stl_binary") read_mesh_bytes(&read_stl_binary, data);
  else if (target == "fuzz_manifest") read_manifest_bytes(data);
  else if (target == "fuzz_symmetry_truth") read_symmetry_truth_bytes(data);
  else if (target == "fuzz_result_reader") read_result_bytes(data);
  else return false;
  return true;
}

}  // namespace rsym::fuzz
