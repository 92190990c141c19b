// RESULTS/index.h5 of `rsym batch` / `rsym merge`: one HDF5 file whose /<set>/<shape> are
// external links to the root group of each shape's results file RESULTS/<set>/<shape>.h5, so
// a reader opens one file and reaches every shape (h5py: index["tosca_isometric/cat0"]).
//
// Link targets are stored relative to the index ("<set>/<shape>.h5"). HDF5 looks for a relative
// target (after HDF5_EXT_PREFIX and any H5Pset_elink_prefix) in the directory of the file
// holding the link, then in the working directory, so RESULTS/ can be moved or copied whole.
// HDF5 refuses to follow a link into a file the process already has open with another
// close degree: close a shape file before reaching it through the index.
#pragma once

#include <string>
#include <vector>

namespace rsym {

struct IndexLink {
  std::string set;          // group under the root
  std::string shape;        // link name inside the group
  std::string target_file;  // relative to the index file's directory, e.g. "set/shape.h5"
};

// Writes the index (as a temporary, io/output_file.h, renamed to PATH on success) with root attributes
// rsym_version and shapes (the number of links). Throws OutputException.
void write_index_file(const std::string& path, const std::vector<IndexLink>& links,
                      const std::string& rsym_version);

}  // namespace rsym
