// The dataset manifest of `rsym batch` (and `rsym eval`): datasets.txt at the repository top.
//
// One shape per line, whitespace-separated columns; '#' starts a comment, blank lines are
// ignored:
//   set  shape  mesh  truth_format  truth_files  [key=value ...]
// mesh and truth files are paths relative to the data root (absolute paths are kept);
// truth_files is a comma-separated list; "-" in both truth columns means "no ground truth".
// key=value pairs override detect parameters for that shape, by the names of
// DetectParameters::to_json() (engine/detect_options.h lists them).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/detect_parameters.h"
#include "kernels/errors.h"

namespace rsym {

struct ManifestEntry {
  std::string set;                  // e.g. "tosca_isometric": a directory name under RESULTS/
  std::string shape;                // e.g. "cat0": unique within its set
  std::string mesh_path;            // as written, relative to the data root
  std::string truth_format;         // e.g. "tosca-sym"; empty when the line says "-"
  std::vector<std::string> truth_files;  // as written, relative to the data root
  std::vector<std::pair<std::string, std::string>> overrides;  // key=value, in line order
  int line = 0;                     // 1-based line number in the manifest

  std::string key() const { return set + "/" + shape; }  // what --only matches
};

struct DatasetManifest {
  std::string path;                   // the manifest file, as given
  std::string default_data_root;      // see default_data_root() below
  std::vector<ManifestEntry> entries;  // in file order
};

// A manifest that cannot be used. The message is one line: "datasets.txt:12: problem".
class ManifestException : public InvalidInputException {
 public:
  using InvalidInputException::InvalidInputException;
};

// Parses and checks the manifest: five columns at least, set and shape names safe as file
// and HDF5 link names ([A-Za-z0-9_.+-], not starting with '.'), no duplicate set/shape,
// overrides that apply_parameter_override() accepts. Throws ManifestException (also for an
// unreadable file, "datasets.txt: cannot read (No such file or directory)").
DatasetManifest read_dataset_manifest(const std::string& path);

// `base` with the entry's overrides applied (they were checked by read_dataset_manifest).
DetectParameters entry_parameters(const ManifestEntry& entry, const DetectParameters& base);

// The data root when --data-root is not given: the default directory docs/BATCH.md names
// (`--data-root`), relative to the manifest's directory, when it exists; else the manifest's
// directory itself.
std::string default_data_root(const std::string& manifest_path);

// `path` when absolute, else data_root/path.
std::string resolve_data_path(const std::string& data_root, const std::string& path);

// The entries whose key() ("set/shape") matches the fnmatch glob `only` (every entry when
// `only` is empty), in file order; pointers into `manifest`.
std::vector<const ManifestEntry*> select_manifest_entries(const DatasetManifest& manifest,
                                                          const std::string& only);

}  // namespace rsym
