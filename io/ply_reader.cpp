// The PLY reader: ASCII, binary little endian and binary big endian, any element and
// property layout; only the vertex coordinates and the face corner lists are kept.
#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "io/mesh_format_readers.h"
#include "io/mesh_reader_common.h"

namespace rsym::mesh_reading {
namespace {

enum class PlyScalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parse_ply_scalar(std::string_view name, PlyScalar& type) {
  struct Named {
    std::string_view name;
    PlyScalar type;
  };
  static constexpr Named kTypes[] = {
      {"char", PlyScalar::Int8},      {"int8", PlyScalar::Int8},
      {"uchar", PlyScalar::UInt8},    {"uint8", PlyScalar::UInt8},
      {"short", PlyScalar::Int16},    {"int16", PlyScalar::Int16},
      {"ushort", PlyScalar::UInt16},  {"uint16", PlyScalar::UInt16},
      {"int", PlyScalar::Int32},      {"int32", PlyScalar::Int32},
      {"uint", PlyScalar::UInt32},    {"uint32", PlyScalar::UInt32},
      {"float", PlyScalar::Float32},  {"float32", PlyScalar::Float32},
      {"double", PlyScalar::Float64}, {"float64", PlyScalar::Float64}};
  for (const Named& named : kTypes) {
    if (named.name == name) {
      type = named.type;
      return true;
    }
  }
  return false;
}

size_t scalar_size(PlyScalar type) {
  switch (type) {
    case PlyScalar::Int8:
    case PlyScalar::UInt8:
      return 1;
    case PlyScalar::Int16:
    case PlyScalar::UInt16:
      return 2;
    case PlyScalar::Int32:
    case PlyScalar::UInt32:
    case PlyScalar::Float32:
      return 4;
    case PlyScalar::Float64:
      return 8;
  }
  return 0;
}

bool is_integral(PlyScalar type) {
  return type != PlyScalar::Float32 && type != PlyScalar::Float64;
}

// What the reader does with a property's values.
enum class PlyRole { Skip, X, Y, Z, FaceCorners };

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyScalar count_type = PlyScalar::UInt8;  // lists only
  PlyScalar value_type = PlyScalar::Float32;
  PlyRole role = PlyRole::Skip;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  long header_line = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::Ascii;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;  // first byte after the "end_header" line
  long header_lines = 0;   // lines up to and including "end_header"
};

void split_words(std::string_view line, std::vector<std::string_view>& words) {
  words.clear();
  size_t position = 0;
  while (position < line.size()) {
    while (position < line.size() && is_blank(line[position])) ++position;
    const size_t start = position;
    while (position < line.size() && !is_blank(line[position])) ++position;
    if (position > start) words.push_back(line.substr(start, position - start));
  }
}

PlyHeader parse_ply_header(std::string_view data, const ErrorReporter& errors) {
  PlyHeader header;
  std::vector<std::string_view> words;
  LineSplitter lines(data);
  std::string_view text_line;
  long line = 0;
  bool saw_format = false;
  bool saw_end = false;
  while (!saw_end && lines.next(text_line)) {
    split_words(text_line, words);
    ++line;
    if (line == 1) {
      if (words.size() != 1 || !equals_ignoring_case(words[0], "ply")) {
        errors.fail("line 1: not a PLY file (the first line must be 'ply')");
      }
      continue;
    }
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    const std::string_view keyword = words[0];
    if (keyword == "format") {
      if (words.size() < 2) errors.fail_at_line(line, "the format line names no format");
      if (words[1] == "ascii") {
        header.encoding = PlyEncoding::Ascii;
      } else if (words[1] == "binary_little_endian") {
        header.encoding = PlyEncoding::BinaryLittleEndian;
      } else if (words[1] == "binary_big_endian") {
        header.encoding = PlyEncoding::BinaryBigEndian;
      } else {
        errors.fail_at_line(line, "unknown PLY format " + quote_token(words[1]));
      }
      saw_format = true;
    } else if (keyword == "element") {
      if (words.size() != 3) errors.fail_at_line(line, "an element line needs a name and a count");
      PlyElement element;
      element.name = std::string(words[1]);
      element.header_line = line;
      if (!parse_integer(words[2], element.count) || element.count < 0) {
        errors.fail_at_line(line, "element " + quote_token(words[1]) + " has count " +
                                      quote_token(words[2]) + ", not a number of elements");
      }
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) errors.fail_at_line(line, "a property before any element");
      PlyProperty property;
      const bool is_list = words.size() >= 2 && words[1] == "list";
      if (words.size() != (is_list ? 5u : 3u)) {
        errors.fail_at_line(line, is_list ? "a list property needs 'list <count type> <index "
                                            "type> <name>'"
                                          : "a property needs '<type> <name>'");
      }
      property.is_list = is_list;
      const std::string_view value_type_name = is_list ? words[3] : words[1];
      if (is_list && !parse_ply_scalar(words[2], property.count_type)) {
        errors.fail_at_line(line, "unknown property type " + quote_token(words[2]));
      }
      if (!parse_ply_scalar(value_type_name, property.value_type)) {
        errors.fail_at_line(line, "unknown property type " + quote_token(value_type_name));
      }
      property.name = std::string(words.back());
      header.elements.back().properties.push_back(std::move(property));
    } else if (keyword == "end_header") {
      saw_end = true;
    } else {
      errors.fail_at_line(line, "unknown PLY header keyword " + quote_token(keyword));
    }
  }
  if (!saw_end) errors.fail("truncated: the PLY header has no 'end_header' line");
  if (!saw_format) errors.fail("the PLY header has no 'format' line");
  header.body_offset = lines.position();
  header.header_lines = line;
  return header;
}

// Where a PLY body reader is, for messages: item `index` of `element`.
struct PlyPosition {
  const PlyElement* element = nullptr;
  long long index = 0;

  std::string describe() const { return element->name + " " + str(index); }
  std::string truncation() const {
    return "truncated: the data ends in " + describe() + " but the header declares " +
           str(element->count) + " '" + element->name + "' elements";
  }
};

// PLY values from ASCII text: one whitespace-separated token per value.
class PlyAsciiValues {
 public:
  // body: the text after the header; header_lines: lines before it (for line numbers).
  PlyAsciiValues(std::string_view body, long header_lines, const ErrorReporter& errors)
      : scanner_(body, '\0', header_lines), errors_(errors) {}

  PlyPosition position;

  double real(PlyScalar /*type*/) {
    const std::string_view token = next();
    double value = 0;
    if (!parse_real(token, value))
      fail(position.describe() + ": value " + quote_token(token) + " is not a number");
    return value;
  }
  long long integer(PlyScalar /*type*/) {
    const std::string_view token = next();
    long long value = 0;
    if (!parse_integer(token, value))
      fail(position.describe() + ": value " + quote_token(token) + " is not an integer");
    return value;
  }
  void skip(PlyScalar /*type*/, long long count) {
    for (long long i = 0; i < count; ++i) next();
  }
  [[noreturn]] void fail(const std::string& problem) const {
    errors_.fail_at_line(scanner_.line_number(), problem);
  }

 private:
  std::string_view next() {
    std::string_view token;
    if (!scanner_.next_token(token)) errors_.fail(position.truncation());
    return token;
  }

  TextScanner scanner_;
  const ErrorReporter& errors_;
};

bool host_is_little_endian() {
  const std::uint16_t probe = 1;
  unsigned char first_byte = 0;
  std::memcpy(&first_byte, &probe, 1);
  return first_byte == 1;
}

// PLY values from binary data of either byte order.
class PlyBinaryValues {
 public:
  // body: the bytes after the header; little_endian: the file's byte order.
  PlyBinaryValues(std::string_view body, bool little_endian, const ErrorReporter& errors)
      : body_(body), swap_bytes_(little_endian != host_is_little_endian()), errors_(errors) {}

  PlyPosition position;

  double real(PlyScalar type) { return take_as<double>(type); }
  // Only called for integral types (the header check guarantees it for list counts/indices).
  long long integer(PlyScalar type) { return take_as<long long>(type); }
  void skip(PlyScalar type, long long count) {
    // count < 2^32 and sizes <= 8, so the product cannot overflow.
    const auto bytes = static_cast<unsigned long long>(count) * scalar_size(type);
    require(bytes);
    offset_ += bytes;
  }
  [[noreturn]] void fail(const std::string& problem) const { errors_.fail(problem); }

 private:
  void require(unsigned long long bytes) const {
    if (bytes > body_.size() - offset_) errors_.fail(position.truncation());
  }

  // The next value, stored as `type`, converted to Result.
  template <class Result>
  Result take_as(PlyScalar type) {
    switch (type) {
      case PlyScalar::Int8:
        return static_cast<Result>(take<std::int8_t>());
      case PlyScalar::UInt8:
        return static_cast<Result>(take<std::uint8_t>());
      case PlyScalar::Int16:
        return static_cast<Result>(take<std::int16_t>());
      case PlyScalar::UInt16:
        return static_cast<Result>(take<std::uint16_t>());
      case PlyScalar::Int32:
        return static_cast<Result>(take<std::int32_t>());
      case PlyScalar::UInt32:
        return static_cast<Result>(take<std::uint32_t>());
      case PlyScalar::Float32:
        return static_cast<Result>(take<float>());
      case PlyScalar::Float64:
        return static_cast<Result>(take<double>());
    }
    return 0;
  }

  template <class T>
  T take() {
    require(sizeof(T));
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, body_.data() + offset_, sizeof(T));
    if (swap_bytes_) std::reverse(bytes, bytes + sizeof(T));
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }

  std::string_view body_;
  bool swap_bytes_;
  const ErrorReporter& errors_;
  size_t offset_ = 0;
};

// Reads every element of the body in header order: vertices into the builder, faces'
// corner lists as polygons, every other element and property skipped.
template <class Values>
void read_ply_body(const std::vector<PlyElement>& elements, const PlyElement* vertex_element,
                   Values& values, MeshBuilder& builder) {
  const long long vertex_count = vertex_element->count;
  std::vector<int> corners;
  for (const PlyElement& element : elements) {
    // An element without properties occupies no bytes, however many items it declares.
    if (element.properties.empty()) continue;
    values.position.element = &element;
    for (long long item = 0; item < element.count; ++item) {
      values.position.index = item;
      double xyz[3] = {0, 0, 0};
      for (const PlyProperty& property : element.properties) {
        if (property.role == PlyRole::FaceCorners) {
          const long long corner_count = values.integer(property.count_type);
          if (corner_count < 3) {
            values.fail("face " + str(item) + " has " + str(corner_count) +
                        " corners; a face needs at least 3");
          }
          corners.clear();
          for (long long corner = 0; corner < corner_count; ++corner) {
            const long long index = values.integer(property.value_type);
            if (index < 0) {
              values.fail("face " + str(item) + " has negative vertex index " + str(index));
            }
            if (index >= vertex_count) {
              values.fail("face " + str(item) + " refers to vertex " + str(index) +
                          " but the file has " + str(vertex_count) + " vertices");
            }
            corners.push_back(static_cast<int>(index));
          }
          builder.add_polygon(corners.data(), static_cast<int>(corners.size()));
        } else if (property.is_list) {
          const long long length = values.integer(property.count_type);
          if (length < 0) {
            values.fail(values.position.describe() + ": list " + quote_token(property.name) +
                        " has negative length " + str(length));
          }
          values.skip(property.value_type, length);
        } else if (property.role == PlyRole::Skip) {
          values.skip(property.value_type, 1);
        } else {
          xyz[static_cast<int>(property.role) - static_cast<int>(PlyRole::X)] =
              values.real(property.value_type);
        }
      }
      if (&element == vertex_element) {
        if (!coordinates_usable(xyz)) {
          values.fail("vertex " + str(item) + " has " + coordinate_problem(xyz));
        }
        builder.add_vertex(xyz);
      }
    }
  }
}

}  // namespace

MeshReadResult read_ply(std::string_view data, const ErrorReporter& errors) {
  PlyHeader header = parse_ply_header(data, errors);
  PlyElement* vertex_element = nullptr;
  PlyElement* face_element = nullptr;
  for (PlyElement& element : header.elements) {
    if (element.name == "vertex" && !vertex_element) vertex_element = &element;
    if (element.name == "face" && !face_element) face_element = &element;
  }
  if (!vertex_element) errors.fail("the PLY header declares no 'vertex' element");
  for (PlyElement* element : {vertex_element, face_element}) {
    if (element && element->count > INT_MAX) {
      errors.fail_at_line(element->header_line,
                          element->name + " count " + str(element->count) + " is too large");
    }
  }
  for (const char axis : {'x', 'y', 'z'}) {
    PlyProperty* found = nullptr;
    for (PlyProperty& property : vertex_element->properties) {
      if (property.name == std::string(1, axis)) found = &property;
    }
    if (!found || found->is_list) {
      errors.fail_at_line(
          vertex_element->header_line,
          std::string("the 'vertex' element has no scalar '") + axis + "' property");
    }
    found->role = static_cast<PlyRole>(static_cast<int>(PlyRole::X) + (axis - 'x'));
  }
  if (face_element) {
    PlyProperty* corners = nullptr;
    for (PlyProperty& property : face_element->properties) {
      if (property.is_list && !corners &&
          (property.name == "vertex_indices" || property.name == "vertex_index"))
        corners = &property;
    }
    if (!corners) {
      errors.fail_at_line(face_element->header_line,
                          "the 'face' element has no 'vertex_indices' list property");
    }
    if (!is_integral(corners->count_type) || !is_integral(corners->value_type)) {
      errors.fail_at_line(face_element->header_line,
                          "the face 'vertex_indices' list must use integer types");
    }
    corners->role = PlyRole::FaceCorners;
  }
  for (PlyElement& element : header.elements) {
    for (PlyProperty& property : element.properties) {
      if (property.is_list && !is_integral(property.count_type)) {
        errors.fail_at_line(element.header_line,
                            "list " + quote_token(property.name) + " has a non-integer count type");
      }
    }
  }

  const std::string_view body = data.substr(header.body_offset);
  // Every item of an element with properties takes at least one byte of the body (a binary
  // scalar, or an ASCII token), so a count beyond the body's size cannot be read.
  for (const PlyElement& element : header.elements) {
    if (!element.properties.empty() && element.count > static_cast<long long>(body.size())) {
      errors.fail_at_line(element.header_line, "element " + quote_token(element.name) + " declares " +
                                                   str(element.count) + " items, but the body has only " +
                                                   str(static_cast<long long>(body.size())) + " bytes");
    }
  }
  MeshBuilder builder;
  builder.reserve(capped_reservation(vertex_element->count, body.size(), 4),
                  face_element ? capped_reservation(face_element->count, body.size(), 4) : 0);
  const char* format = "ply-ascii";
  if (header.encoding == PlyEncoding::Ascii) {
    PlyAsciiValues values(body, header.header_lines, errors);
    read_ply_body(header.elements, vertex_element, values, builder);
  } else {
    const bool little_endian = header.encoding == PlyEncoding::BinaryLittleEndian;
    format = little_endian ? "ply-binary-le" : "ply-binary-be";
    PlyBinaryValues values(body, little_endian, errors);
    read_ply_body(header.elements, vertex_element, values, builder);
  }
  require_vertices_and_faces(builder, errors);
  return builder.finish(format);
}

}  // namespace rsym::mesh_reading
