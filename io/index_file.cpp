#include "io/index_file.h"

#include "io/hdf5_file.h"

namespace rsym {

void write_index_file(const std::string& path, const std::vector<IndexLink>& links,
                      const std::string& rsym_version) {
  Hdf5Writer file(path);
  file.write_attribute("/", "rsym_version", rsym_version);
  file.write_attribute("/", "shapes", links.size());
  for (const IndexLink& link : links)
    file.write_external_link("/" + link.set + "/" + link.shape, link.target_file);
  file.close();
}

}  // namespace rsym
