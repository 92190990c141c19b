// RESULTS/index.h5 of `rsym batch` / `rsym merge`: one HDF5 file whose /<set>/<shape> are
// external links to the root group of each shape's results file RESULTS/<set>/<shape>.h5, so
// a reader opens one file and reaches every shape (h5py: index["tosca_isometric/cat0"]).
//
// Link targets are stored relative to the index ("<set>/<shape>.h5"). HDF5 resolves a relative
// target against the directory of the file holding the link when it is not found relative to
// the working directory, so the directory can be moved or copied as a whole.
#pragma once

#include <string>
#include <vector>

namespace rsym {

struct IndexLink {
  std::string set;          // group under the root
  std::string shape;        // link name inside the group
  std::string target_file;  // relative to the index file's directory, e.g. "set/shape.h5"
};

// Writes the index (as PATH.tmp, renamed to PATH on success) with root attributes
// rsym_version and shapes (the number of links). Throws OutputException.
void write_index_file(const std::string& path, const std::vector<IndexLink>& links,
                      const std::string& rsym_version);

}  // namespace rsym
