#include "io/text_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "io/output_file.h"
#include "kernels/errors.h"

namespace rsym {

void write_text_file_atomic(const std::string& path, const std::string& text) {
  TemporaryOutput temporary(path);
  {
    std::ofstream out(temporary.path(), std::ios::trunc | std::ios::binary);
    if (!out)
      throw OutputException(path + ": cannot create " + temporary.path() + " (" + std::strerror(errno) + ")");
    out << text;
    out.flush();
    if (!out) throw OutputException(path + ": cannot write " + temporary.path());
  }
  temporary.commit();
}

}  // namespace rsym
