// The OBJ reader (Wavefront: "v" vertices and "f" faces; everything else is skipped).
#include <algorithm>
#include <climits>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "io/mesh_format_readers.h"
#include "io/mesh_reader_common.h"

namespace rsym::mesh_reading {
namespace {

bool is_obj_keyword(std::string_view word) {
  static constexpr std::string_view kKeywords[] = {"v", "vt", "vn", "vp", "f",      "l",
                                                   "p", "g",  "o",  "s",  "usemtl", "mtllib"};
  return std::find(std::begin(kKeywords), std::end(kKeywords), word) != std::end(kKeywords);
}

}  // namespace

// Whether the first meaningful line starts with an OBJ keyword ("v", "f", "o", ...).
bool looks_like_obj(std::string_view text) {
  TextScanner scanner(text, '#');
  std::string_view keyword;
  return scanner.next_line() && scanner.next_token_in_line(keyword) && is_obj_keyword(keyword);
}

MeshReadResult read_obj(std::string_view text, const ErrorReporter& errors) {
  TextScanner scanner(text, '#');
  MeshBuilder builder;
  // Positive indices may name vertices defined further down; they are checked at the end.
  struct ForwardReference {
    long line;
    long long face;
    long long index;  // as written, 1-based
  };
  std::vector<ForwardReference> forward_references;
  std::vector<int> corners;
  std::string_view keyword, token;
  while (scanner.next_line()) {
    scanner.next_token_in_line(keyword);
    const long line = scanner.line_number();
    if (keyword == "v") {
      const long long vertex = builder.vertex_count() + 1;
      double xyz[3];
      for (int axis = 0; axis < 3; ++axis) {
        if (!scanner.next_token_in_line(token)) {
          errors.fail_at_line(
              line, "vertex " + str(vertex) + " has only " + str(axis) + " coordinates, not 3");
        }
        if (!parse_real(token, xyz[axis])) {
          errors.fail_at_line(line, "vertex " + str(vertex) + ": coordinate " + quote_token(token) +
                                        " is not a number");
        }
      }
      if (!coordinates_usable(xyz)) {
        errors.fail_at_line(line, "vertex " + str(vertex) + " has " + coordinate_problem(xyz));
      }
      builder.add_vertex(xyz);  // the optional weight w (and vertex colours) are ignored
    } else if (keyword == "f") {
      const long long face = builder.face_count() + 1;
      corners.clear();
      while (scanner.next_token_in_line(token)) {
        // "v", "v/vt", "v//vn", "v/vt/vn": only the vertex index matters.
        const std::string_view index_text = token.substr(0, token.find('/'));
        long long index = 0;
        if (!parse_integer(index_text, index)) {
          errors.fail_at_line(line, "face " + str(face) + ": vertex index " + quote_token(token) +
                                        " is not a number");
        }
        if (index == 0) {
          errors.fail_at_line(line,
                              "face " + str(face) + " has vertex index 0 (OBJ indices start at 1)");
        }
        long long resolved = 0;
        if (index < 0) {
          // Relative: -1 is the most recently defined vertex.
          resolved = builder.vertex_count() + index;
          if (resolved < 0) {
            errors.fail_at_line(line, "face " + str(face) + " has relative vertex index " +
                                          str(index) + " but only " + str(builder.vertex_count()) +
                                          " vertices precede it");
          }
        } else {
          if (index > INT_MAX) {
            errors.fail_at_line(line, "face " + str(face) + " refers to vertex " + str(index) +
                                          ", beyond any vertex count");
          }
          resolved = index - 1;
          if (resolved >= builder.vertex_count()) {
            forward_references.push_back({line, face, index});
          }
        }
        corners.push_back(static_cast<int>(resolved));
      }
      if (corners.size() < 3) {
        errors.fail_at_line(line, "face " + str(face) + " has " + str(corners.size()) +
                                      " corners; a face needs at least 3");
      }
      builder.add_polygon(corners.data(), static_cast<int>(corners.size()));
    }
    // Everything else (vt, vn, g, o, s, usemtl, mtllib, l, curves ...) is not geometry that a
    // triangle mesh holds and is skipped.
  }
  for (const ForwardReference& reference : forward_references) {
    if (reference.index > builder.vertex_count()) {
      errors.fail_at_line(reference.line, "face " + str(reference.face) + " refers to vertex " +
                                              str(reference.index) + " but the file has " +
                                              str(builder.vertex_count()) + " vertices");
    }
  }
  require_vertices_and_faces(builder, errors);
  return builder.finish("obj");
}

}  // namespace rsym::mesh_reading
