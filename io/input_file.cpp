#include "io/input_file.h"

#include <filesystem>
#include <system_error>

namespace rsym {
namespace {

// How a file that is not regular is named in messages.
const char* file_type_name(std::filesystem::file_type type) {
  switch (type) {
    case std::filesystem::file_type::fifo:
      return "a FIFO";
    case std::filesystem::file_type::character:
      return "a character device";
    case std::filesystem::file_type::block:
      return "a block device";
    case std::filesystem::file_type::socket:
      return "a socket";
    default:
      return "of an unknown type";
  }
}

}  // namespace

std::string input_file_problem(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code status_error;
  const fs::file_status status = fs::status(path, status_error);
  if (status.type() == fs::file_type::not_found) return "no such file";
  if (status_error) return "cannot be read: " + status_error.message();
  if (status.type() == fs::file_type::directory) return "is a directory";
  if (status.type() != fs::file_type::regular)
    return std::string("not a regular file (") + file_type_name(status.type()) + ")";
  return "";
}

}  // namespace rsym
