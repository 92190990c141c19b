// read_mesh(): reads the whole file into memory, chooses the format and hands the content to
// that format's reader (mesh_format_readers.h). Every reader parses the file held in memory:
// text with a zero-copy line/token scanner and std::from_chars, binary with memcpy and byte
// swapping, because per-token iostream extraction is an order of magnitude too slow for the
// 60k-vertex meshes rsym is run on.
#include "io/mesh_reader.h"

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string_view>
#include <system_error>

#include "io/input_file.h"
#include "io/mesh_format_readers.h"
#include "io/mesh_reader_common.h"

namespace rsym {

using namespace mesh_reading;

namespace {

// The largest mesh file read_mesh() reads (2 GiB). The whole file is held in memory, so this
// bounds what a wrong path (a disk image, a huge log) can take; the meshes rsym works on are
// far smaller (a 2 GiB binary STL holds 43 million triangles).
constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{1} << 31;

std::string size_limit_text() {
  return str(static_cast<long long>(kMaxMeshFileBytes)) + " bytes (2 GiB)";
}

std::string read_whole_file(const std::string& path, const ErrorReporter& errors) {
  namespace fs = std::filesystem;
  // The path is only stat()ed until it is known to be a regular file: opening a FIFO blocks
  // until a writer appears, and a device such as /dev/zero never ends.
  const std::string problem = input_file_problem(path);
  if (problem == "is a directory") errors.fail("is a directory, not a mesh file");
  if (!problem.empty()) errors.fail(problem);
  std::error_code size_error;
  const std::uintmax_t expected_size = fs::file_size(path, size_error);
  if (!size_error && expected_size > kMaxMeshFileBytes) {
    errors.fail("the file has " + str(static_cast<long long>(expected_size)) +
                " bytes, more than the limit of " + size_limit_text());
  }

  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  if (!file) {
    const int open_error = errno;
    if (open_error == ENOENT) errors.fail("no such file");
    if (open_error == EACCES) errors.fail("cannot be read: permission denied");
    errors.fail(std::string("cannot be opened: ") + std::strerror(open_error));
  }
  std::string content;
  if (!size_error) content.reserve(expected_size);
  // Chunked and bounded again while reading: a regular file may hold more than its size says
  // (files in /proc say 0 bytes) or grow while it is read.
  char chunk[1 << 16];
  size_t got = 0;
  while ((got = std::fread(chunk, 1, sizeof(chunk), file.get())) > 0) {
    if (content.size() + got > kMaxMeshFileBytes) {
      errors.fail("the file holds more than the limit of " + size_limit_text());
    }
    content.append(chunk, got);
  }
  if (std::ferror(file.get())) {
    errors.fail(std::string("cannot be read: ") + std::strerror(errno));
  }
  return content;
}

enum class Format { Off, Obj, Ply, StlAscii, StlBinary };

// The file's text without a leading UTF-8 byte order mark, which some editors on Windows write.
std::string_view without_byte_order_mark(std::string_view data) {
  if (data.substr(0, 3) == "\xEF\xBB\xBF") data.remove_prefix(3);
  return data;
}

// The first whitespace-separated word of `text`.
std::string_view first_word(std::string_view text) {
  size_t start = 0;
  while (start < text.size() && (is_blank(text[start]) || text[start] == '\n')) ++start;
  size_t end = start;
  while (end < text.size() && end - start < 64 && !is_blank(text[end]) && text[end] != '\n') {
    ++end;
  }
  return text.substr(start, end - start);
}

std::string lowercase_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

// data: the whole file; text: the same without a leading byte order mark.
Format choose_format(std::string_view data, std::string_view text, const std::string& path,
                     const ErrorReporter& errors) {
  // Decided first: a binary STL's 80-byte header may start with "solid" like an ASCII one.
  if (has_binary_stl_size(data)) return Format::StlBinary;
  const std::string_view head = data.substr(0, 4096);
  const bool head_is_binary = head.find('\0') != std::string_view::npos;
  const std::string_view word = first_word(text);
  if (word.empty()) errors.fail("empty file (only blank space)");
  if (equals_ignoring_case(word, "ply")) return Format::Ply;
  if (looks_like_off_keyword(word)) return Format::Off;
  const bool starts_with_solid = equals_ignoring_case(word, "solid");
  if (starts_with_solid && !head_is_binary &&
      (head.find("facet") != std::string_view::npos ||
       head.find("endsolid") != std::string_view::npos))
    return Format::StlAscii;

  const std::string extension = lowercase_extension(path);
  if (extension == ".stl") {
    return starts_with_solid && !head_is_binary ? Format::StlAscii : Format::StlBinary;
  }
  if (extension == ".ply") return Format::Ply;  // the reader reports the missing magic
  if (head_is_binary) {
    errors.fail("unknown format: binary content that is neither PLY nor STL");
  }
  if (extension == ".off") return Format::Off;  // OFF without its optional keyword
  if (extension == ".obj" || looks_like_obj(text)) return Format::Obj;
  errors.fail("unknown format (the content is not OFF, OBJ, PLY or STL)");
}

}  // namespace

MeshReadResult read_mesh(const std::string& path) {
  const ErrorReporter errors(path);
  const std::string content = read_whole_file(path, errors);
  if (content.empty()) errors.fail("empty file (0 bytes)");
  const std::string_view data(content);
  // Text formats (and the text header of a binary PLY) are read without the byte order mark;
  // a binary STL's 80-byte header is free-form, so it is read as it is.
  const std::string_view text = without_byte_order_mark(data);
  switch (choose_format(data, text, path, errors)) {
    case Format::Off:
      return read_off(text, errors);
    case Format::Obj:
      return read_obj(text, errors);
    case Format::Ply:
      return read_ply(text, errors);
    case Format::StlAscii:
      return read_stl_ascii(text, errors);
    case Format::StlBinary:
      return read_stl_binary(data, errors);
  }
  errors.fail("unknown format");
}

}  // namespace rsym
