// The OFF reader (Object File Format: optional keyword, counts, vertex lines, face lines).
#include <climits>
#include <string>
#include <string_view>
#include <vector>

#include "io/mesh_format_readers.h"
#include "io/mesh_reader_common.h"

namespace rsym::mesh_reading {
namespace {

// OFF variants with extra per-vertex columns ("ST" texture, "C" colour, "N" normal) are read
// by taking the first three columns; 4OFF / nOFF (other dimensions) cannot be.
bool is_off_keyword(std::string_view word) {
  if (word.size() < 3 || word.substr(word.size() - 3) != "OFF") return false;
  std::string_view prefix = word.substr(0, word.size() - 3);
  if (prefix.substr(0, 2) == "ST") prefix.remove_prefix(2);
  if (!prefix.empty() && prefix.front() == 'C') prefix.remove_prefix(1);
  if (!prefix.empty() && prefix.front() == 'N') prefix.remove_prefix(1);
  return prefix.empty();
}

}  // namespace

bool looks_like_off_keyword(std::string_view word) {
  return word.size() >= 3 && word.size() <= 8 && word.substr(word.size() - 3) == "OFF";
}

MeshReadResult read_off(std::string_view text, const ErrorReporter& errors) {
  TextScanner scanner(text, '#');
  std::string_view token;
  if (!scanner.next_line() || !scanner.next_token_in_line(token)) {
    errors.fail("the file holds only comments and blank space");
  }
  // The keyword is optional in OFF; without it the first token is already the vertex count.
  bool token_is_pending_count = true;
  if (looks_like_off_keyword(token)) {
    if (!is_off_keyword(token)) {
      errors.fail_at_line(scanner.line_number(), "OFF variant " + quote_token(token) +
                                                     " (not 3-dimensional) is not supported");
    }
    token_is_pending_count = false;
  }
  const auto next_count = [&](const char* what) {
    if (!token_is_pending_count && !scanner.next_token(token)) {
      errors.fail("truncated: the file ends before the " + std::string(what));
    }
    token_is_pending_count = false;
    if (equals_ignoring_case(token, "BINARY")) {
      errors.fail_at_line(scanner.line_number(), "binary OFF is not supported");
    }
    long long count = 0;
    if (!parse_integer(token, count)) {
      errors.fail_at_line(scanner.line_number(),
                          std::string(what) + " " + quote_token(token) + " is not a number");
    }
    if (count < 0 || count > INT_MAX) {
      errors.fail_at_line(scanner.line_number(),
                          std::string(what) + " " + str(count) + " is out of range");
    }
    return static_cast<int>(count);
  };
  const int vertex_count = next_count("vertex count");
  const int face_count = next_count("face count");
  scanner.skip_rest_of_line();  // the edge count, which nothing uses

  MeshBuilder builder;
  builder.reserve(capped_reservation(vertex_count, text.size(), 6),
                  capped_reservation(face_count, text.size(), 8));
  for (int vertex = 0; vertex < vertex_count; ++vertex) {
    if (!scanner.next_line()) {
      errors.fail("truncated: the header says " + str(vertex_count) +
                  " vertices but the file ends after " + str(vertex));
    }
    double xyz[3];
    for (int axis = 0; axis < 3; ++axis) {
      if (!scanner.next_token_in_line(token)) {
        errors.fail_at_line(scanner.line_number(), "vertex " + str(vertex) + " has only " +
                                                       str(axis) + " coordinates, not 3");
      }
      if (!parse_real(token, xyz[axis])) {
        errors.fail_at_line(scanner.line_number(), "vertex " + str(vertex) + ": coordinate " +
                                                       quote_token(token) + " is not a number");
      }
    }
    if (!coordinates_usable(xyz)) {
      errors.fail_at_line(scanner.line_number(),
                          "vertex " + str(vertex) + " has " + coordinate_problem(xyz));
    }
    builder.add_vertex(xyz);  // further columns (colour, normal, texture) are ignored
  }

  std::vector<int> corners;
  for (int face = 0; face < face_count; ++face) {
    if (!scanner.next_line()) {
      errors.fail("truncated: the header says " + str(face_count) +
                  " faces but the file ends after " + str(face));
    }
    const long line = scanner.line_number();
    long long corner_count = 0;
    scanner.next_token_in_line(token);
    if (!parse_integer(token, corner_count)) {
      errors.fail_at_line(
          line, "face " + str(face) + ": corner count " + quote_token(token) + " is not a number");
    }
    if (corner_count < 3) {
      errors.fail_at_line(line, "face " + str(face) + " has " + str(corner_count) +
                                    " corners; a face needs at least 3");
    }
    corners.clear();
    for (long long corner = 0; corner < corner_count; ++corner) {
      long long index = 0;
      if (!scanner.next_token_in_line(token)) {
        errors.fail_at_line(line, "face " + str(face) + " declares " + str(corner_count) +
                                      " corners but lists only " + str(corner));
      }
      if (!parse_integer(token, index)) {
        errors.fail_at_line(line, "face " + str(face) + ": vertex index " + quote_token(token) +
                                      " is not a number");
      }
      if (index < 0) {
        errors.fail_at_line(line, "face " + str(face) + " has negative vertex index " + str(index));
      }
      if (index >= vertex_count) {
        errors.fail_at_line(line, "face " + str(face) + " refers to vertex " + str(index) +
                                      " but the file has " + str(vertex_count) + " vertices");
      }
      corners.push_back(static_cast<int>(index));
    }
    builder.add_polygon(corners.data(), static_cast<int>(corners.size()));
  }
  require_vertices_and_faces(builder, errors);
  return builder.finish("off");
}

}  // namespace rsym::mesh_reading
