// The STL readers, binary and ASCII.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/mesh_format_readers.h"
#include "io/mesh_reader_common.h"

namespace rsym::mesh_reading {
namespace {

// STL stores each facet's corners separately; corners with bitwise-identical coordinates
// become one vertex (numbered by first occurrence), which is what makes the mesh connected.
// Bitwise rather than tolerant equality: exporters write a shared vertex from the same float,
// and any tolerance would merge distinct vertices of fine meshes.
class StlVertexMerger {
 public:
  explicit StlVertexMerger(MeshBuilder& builder) : builder_(builder) {}

  void reserve(size_t corners) { ids_.reserve(corners / 4); }

  int id_of(const double xyz[3]) {
    Key key;
    std::memcpy(key.bits, xyz, sizeof(key.bits));
    const auto [entry, inserted] = ids_.try_emplace(key, builder_.vertex_count());
    if (inserted) builder_.add_vertex(xyz);
    return entry->second;
  }

 private:
  struct Key {
    std::uint64_t bits[3];
    bool operator==(const Key& other) const {
      return bits[0] == other.bits[0] && bits[1] == other.bits[1] && bits[2] == other.bits[2];
    }
  };
  struct KeyHash {
    size_t operator()(const Key& key) const {
      // splitmix64 finaliser on a combination of the three words: the low bits of float
      // coordinates are often zero, so they must be mixed before the table takes its modulo.
      std::uint64_t h = key.bits[0] * 0x9E3779B97F4A7C15ull;
      h ^= key.bits[1] + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
      h ^= key.bits[2] + 0x85157AF5ull + (h << 6) + (h >> 2);
      h ^= h >> 30;
      h *= 0xBF58476D1CE4E5B9ull;
      h ^= h >> 27;
      h *= 0x94D049BB133111EBull;
      h ^= h >> 31;
      return static_cast<size_t>(h);
    }
  };

  MeshBuilder& builder_;
  std::unordered_map<Key, int, KeyHash> ids_;
};

std::uint32_t little_endian_u32(const char* bytes) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes);
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

float little_endian_float(const char* bytes) {
  const std::uint32_t bits = little_endian_u32(bytes);
  float value;
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}

constexpr size_t kStlHeaderBytes = 84;    // 80-byte comment + uint32 triangle count
constexpr size_t kStlTriangleBytes = 50;  // normal, 3 corners (12 floats), uint16 attribute

}  // namespace

bool has_binary_stl_size(std::string_view data) {
  if (data.size() < kStlHeaderBytes) return false;
  const std::uint64_t triangles = little_endian_u32(data.data() + 80);
  return data.size() - kStlHeaderBytes == kStlTriangleBytes * triangles;
}

MeshReadResult read_stl_binary(std::string_view data, const ErrorReporter& errors) {
  if (data.size() < kStlHeaderBytes) {
    errors.fail("truncated: a binary STL needs an 84-byte header but the file has " +
                str(static_cast<long long>(data.size())) + " bytes");
  }
  const std::uint64_t triangle_count = little_endian_u32(data.data() + 80);
  const std::uint64_t needed = kStlHeaderBytes + kStlTriangleBytes * triangle_count;
  if (data.size() < needed) {
    errors.fail("truncated: the binary STL header says " +
                str(static_cast<long long>(triangle_count)) + " triangles (" +
                str(static_cast<long long>(needed)) + " bytes) but the file has " +
                str(static_cast<long long>(data.size())) + " bytes");
  }
  // Fewer than 50 bytes after the last triangle (padding some exporters add) are ignored; a
  // whole triangle record or more means the header's count and the file disagree, and
  // reading only the counted triangles would silently drop the rest.
  const std::uint64_t held = (data.size() - kStlHeaderBytes) / kStlTriangleBytes;
  if (held != triangle_count) {
    errors.fail("the binary STL header says " + str(static_cast<long long>(triangle_count)) +
                " triangles but the file's " + str(static_cast<long long>(data.size())) +
                " bytes hold " + str(static_cast<long long>(held)) +
                " (84-byte header, 50 bytes per triangle)");
  }
  MeshBuilder builder;
  builder.reserve(triangle_count / 2, triangle_count);
  StlVertexMerger merger(builder);
  merger.reserve(3 * triangle_count);
  for (std::uint64_t triangle = 0; triangle < triangle_count; ++triangle) {
    const char* corner_bytes = data.data() + kStlHeaderBytes + kStlTriangleBytes * triangle + 12;
    int corners[3];
    for (int corner = 0; corner < 3; ++corner) {
      double xyz[3];
      for (int axis = 0; axis < 3; ++axis) {
        xyz[axis] = little_endian_float(corner_bytes + 12 * corner + 4 * axis);
      }
      if (!coordinates_usable(xyz)) {
        errors.fail("facet " + str(static_cast<long long>(triangle)) + ", vertex " + str(corner) +
                    " has " + coordinate_problem(xyz));
      }
      corners[corner] = merger.id_of(xyz);
    }
    builder.add_polygon(corners, 3);
  }
  require_vertices_and_faces(builder, errors);
  return builder.finish("stl-binary");
}

MeshReadResult read_stl_ascii(std::string_view text, const ErrorReporter& errors) {
  TextScanner scanner(text, '\0');
  MeshBuilder builder;
  StlVertexMerger merger(builder);
  bool in_solid = false;
  bool in_facet = false;
  long long facet = 0;
  std::vector<int> corners;
  std::string_view keyword, token;
  while (scanner.next_line()) {
    scanner.next_token_in_line(keyword);
    const long line = scanner.line_number();
    if (equals_ignoring_case(keyword, "solid")) {
      if (in_solid) errors.fail_at_line(line, "'solid' before the previous solid's 'endsolid'");
      in_solid = true;
    } else if (equals_ignoring_case(keyword, "facet")) {
      if (!in_solid) errors.fail_at_line(line, "'facet' outside a solid");
      if (in_facet) errors.fail_at_line(line, "facet " + str(facet) + " has no 'endfacet'");
      in_facet = true;
      corners.clear();
    } else if (equals_ignoring_case(keyword, "vertex")) {
      if (!in_facet) errors.fail_at_line(line, "'vertex' outside a facet");
      // Built only on error: this runs for every corner of the file.
      const auto vertex = [&] { return "facet " + str(facet) + ", vertex " + str(corners.size()); };
      double xyz[3];
      for (int axis = 0; axis < 3; ++axis) {
        if (!scanner.next_token_in_line(token)) {
          errors.fail_at_line(line, vertex() + " has only " + str(axis) + " coordinates, not 3");
        }
        if (!parse_real(token, xyz[axis])) {
          errors.fail_at_line(line,
                              vertex() + ": coordinate " + quote_token(token) + " is not a number");
        }
      }
      if (!coordinates_usable(xyz)) {
        errors.fail_at_line(line, vertex() + " has " + coordinate_problem(xyz));
      }
      corners.push_back(merger.id_of(xyz));
    } else if (equals_ignoring_case(keyword, "endfacet")) {
      if (!in_facet) errors.fail_at_line(line, "'endfacet' without 'facet'");
      if (corners.size() < 3) {
        errors.fail_at_line(line, "facet " + str(facet) + " has " + str(corners.size()) +
                                      " corners; a face needs at least 3");
      }
      builder.add_polygon(corners.data(), static_cast<int>(corners.size()));
      ++facet;
      in_facet = false;
    } else if (equals_ignoring_case(keyword, "endsolid")) {
      if (in_facet) errors.fail_at_line(line, "'endsolid' inside facet " + str(facet));
      in_solid = false;
    } else if (!equals_ignoring_case(keyword, "outer") &&
               !equals_ignoring_case(keyword, "endloop")) {
      errors.fail_at_line(line, "unexpected " + quote_token(keyword) + " in an ASCII STL");
    }
  }
  if (in_facet) errors.fail("truncated: the file ends inside facet " + str(facet));
  if (in_solid) errors.fail("truncated: the file ends without 'endsolid'");
  require_vertices_and_faces(builder, errors);
  return builder.finish("stl-ascii");
}

}  // namespace rsym::mesh_reading
