// What the mesh format readers share (io-internal, see mesh_reader.h for the public API):
// error messages of one file, a zero-copy line/token scanner for text formats, number parsing
// with std::from_chars, and the builder that collects vertices and polygons and turns them
// into a MeshReadResult. The scanner and the number parsers run once per token of files with
// tens of thousands of vertices, so they are defined here, inline.
#pragma once

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/mesh_reader.h"

namespace rsym::mesh_reading {

// ------------------------------------------------------------------------------------------
// Messages

inline std::string str(long long number) { return std::to_string(number); }

// A token from the file, quoted for a message; cut short and with non-printable bytes shown
// as '?', so that binary garbage still gives a readable message.
std::string quote_token(std::string_view token);

// Throws the InvalidInputException of one file; every message reads "<path>: <problem>" and
// is kept on one line whatever bytes the file (or its name) contained.
class ErrorReporter {
 public:
  // path: the file name as the caller gave it; it prefixes every message. Must outlive the
  // reporter.
  explicit ErrorReporter(const std::string& path) : path_(path) {}

  [[noreturn]] void fail(const std::string& problem) const;
  // line: 1-based line of the text file the problem is on.
  [[noreturn]] void fail_at_line(long line, const std::string& problem) const {
    fail("line " + str(line) + ": " + problem);
  }

 private:
  const std::string& path_;
};

// The largest coordinate magnitude the readers accept. rsym multiplies coordinates (squared
// edge lengths, dot products): with |x| <= 1e150 every product of two coordinates and every
// squared distance between two vertices (at most 3 * (2e150)^2 = 1.2e301) stays finite in
// double, whose largest value is about 1.8e308.
constexpr double kMaxCoordinateMagnitude = 1e150;
constexpr const char* kMaxCoordinateMagnitudeText = "1e150";  // as messages write it

// Whether all three coordinates are finite and at most kMaxCoordinateMagnitude in magnitude
// (NaN fails every comparison). Run for every vertex, so inline.
inline bool coordinates_usable(const double xyz[3]) {
  return std::abs(xyz[0]) <= kMaxCoordinateMagnitude &&
         std::abs(xyz[1]) <= kMaxCoordinateMagnitude &&
         std::abs(xyz[2]) <= kMaxCoordinateMagnitude;
}

// For xyz that fail coordinates_usable(): what is wrong with the first bad coordinate, phrased
// to follow "has ": "a NaN coordinate", "an infinite coordinate" or "a coordinate of magnitude
// 1e+300, beyond what rsym can compute with (|x| <= 1e150)".
std::string coordinate_problem(const double xyz[3]);

// ------------------------------------------------------------------------------------------
// Text scanning and numbers

inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

inline bool equals_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

// Drops a leading '+' (from_chars rejects it, writers emit it); false for "+-1" and "++1".
inline bool strip_plus_sign(std::string_view& token) {
  if (token.empty() || token.front() != '+') return true;
  token.remove_prefix(1);
  return !token.empty() && token.front() != '+' && token.front() != '-';
}

// Parses all of `token` into `value`; false unless the whole token is one number. "nan" and
// "inf" are accepted so that the caller can name the vertex that holds them.
inline bool parse_real(std::string_view token, double& value) {
  if (!strip_plus_sign(token) || token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [stop, error] = std::from_chars(token.data(), end, value);
  if (stop != end) return false;
  if (error == std::errc::result_out_of_range) {
    // from_chars leaves `value` untouched here; strtod gives +-HUGE_VAL on overflow (reported
    // as infinite by the caller) and the nearest subnormal or zero on underflow.
    const std::string terminated(token);
    value = std::strtod(terminated.c_str(), nullptr);
    return true;
  }
  return error == std::errc();
}

// Parses all of `token` as a decimal integer into `value`; false otherwise (also on overflow).
inline bool parse_integer(std::string_view token, long long& value) {
  if (!strip_plus_sign(token) || token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [stop, error] = std::from_chars(token.data(), end, value);
  return error == std::errc() && stop == end;
}

// Splits a text buffer into lines without copying. A line ends at '\n' or at a lone '\r'
// (old Mac line ends). '\r's directly before a '\n' (CRLF, also CR CR LF) are not line ends:
// they stay in the line, where readers count them as blank, so such files have the same lines
// and line numbers as with '\n' alone. The next '\n' and '\r' are searched once and
// remembered, so splitting stays linear in the text size whichever line end the file uses.
class LineSplitter {
 public:
  // text: the buffer (must outlive the splitter).
  explicit LineSplitter(std::string_view text) : text_(text) {
    newline_ = find(0, '\n');
    carriage_return_ = find(0, '\r');
  }

  // The next line, without its line end, into `line`; false at the end of the text.
  bool next(std::string_view& line) {
    if (start_ >= text_.size()) return false;
    if (newline_ < start_) newline_ = find(start_, '\n');
    if (carriage_return_ < start_) carriage_return_ = find(start_, '\r');
    if (carriage_return_ >= return_run_end_) {
      // A new run of '\r's: where it ends tells whether a '\n' follows it.
      return_run_end_ = carriage_return_;
      while (return_run_end_ < text_.size() && text_[return_run_end_] == '\r') ++return_run_end_;
    }
    const bool lone_return = carriage_return_ < newline_ && return_run_end_ != newline_;
    const size_t end = lone_return ? carriage_return_ : newline_;
    line = text_.substr(start_, end - start_);
    start_ = end < text_.size() ? end + 1 : end;
    return true;
  }

  // Offset of the first byte after the lines returned so far (after the last one's line end).
  size_t position() const { return start_; }

 private:
  // The offset of the first `c` at or after `from`; text_.size() when there is none.
  size_t find(size_t from, char c) const {
    const void* found = std::memchr(text_.data() + from, c, text_.size() - from);
    return found ? static_cast<size_t>(static_cast<const char*>(found) - text_.data())
                 : text_.size();
  }

  std::string_view text_;
  size_t start_ = 0;             // where the next line begins
  size_t newline_ = 0;           // the first '\n' at or after start_ (or text_.size())
  size_t carriage_return_ = 0;   // the first '\r' at or after start_ (or text_.size())
  size_t return_run_end_ = 0;    // the end of the run of '\r's carriage_return_ is in
};

// Walks a text buffer line by line (lines as LineSplitter splits them) and token by token
// without copying. Everything from `comment_mark` to the end of the line is ignored, and lines
// without tokens are skipped.
class TextScanner {
 public:
  // text: the buffer (must outlive the scanner); comment_mark: '\0' for none;
  // lines_before: lines preceding `text` in the file, so line numbers match the file.
  TextScanner(std::string_view text, char comment_mark, long lines_before = 0)
      : lines_(text), comment_mark_(comment_mark), line_number_(lines_before) {}

  // Moves to the next line that holds a token; false at the end of the text.
  bool next_line() {
    std::string_view line;
    while (lines_.next(line)) {
      ++line_number_;
      if (comment_mark_ != '\0') {
        const size_t mark = line.find(comment_mark_);
        if (mark != std::string_view::npos) line = line.substr(0, mark);
      }
      size_t first = 0;
      while (first < line.size() && is_blank(line[first])) ++first;
      if (first < line.size()) {
        rest_of_line_ = line.substr(first);
        return true;
      }
    }
    rest_of_line_ = {};
    return false;
  }

  // The next token of the current line into `token`; false when the line has none left.
  bool next_token_in_line(std::string_view& token) {
    size_t first = 0;
    while (first < rest_of_line_.size() && is_blank(rest_of_line_[first])) ++first;
    if (first == rest_of_line_.size()) {
      rest_of_line_ = {};
      return false;
    }
    size_t last = first;
    while (last < rest_of_line_.size() && !is_blank(rest_of_line_[last])) ++last;
    token = rest_of_line_.substr(first, last - first);
    rest_of_line_.remove_prefix(last);
    return true;
  }

  // The next token into `token`, continuing on following lines; false at the end of the text.
  bool next_token(std::string_view& token) {
    while (!next_token_in_line(token)) {
      if (!next_line()) return false;
    }
    return true;
  }

  void skip_rest_of_line() { rest_of_line_ = {}; }

  // 1-based file line of the current line.
  long line_number() const { return line_number_; }

 private:
  LineSplitter lines_;
  char comment_mark_;
  long line_number_;
  std::string_view rest_of_line_;
};

// ------------------------------------------------------------------------------------------
// Mesh assembly

// Collects vertices and already-validated polygons in file order; finish() triangulates the
// polygons (positions are known only then: OBJ faces may precede their vertices).
class MeshBuilder {
 public:
  // Capacity hints; callers cap them by the file size so a lying header cannot exhaust memory.
  void reserve(size_t vertices, size_t faces) {
    coordinates_.reserve(3 * vertices);
    corners_.reserve(3 * faces);
    corner_counts_.reserve(faces);
  }

  void add_vertex(const double xyz[3]) { coordinates_.insert(coordinates_.end(), xyz, xyz + 3); }

  // corners: corner_count >= 3 vertex ids, each in range once all vertices are added.
  void add_polygon(const int* corners, int corner_count) {
    corners_.insert(corners_.end(), corners, corners + corner_count);
    corner_counts_.push_back(corner_count);
    if (corner_count > 3) ++polygons_triangulated_;
  }

  int vertex_count() const { return static_cast<int>(coordinates_.size() / 3); }
  int face_count() const { return static_cast<int>(corner_counts_.size()); }

  // format: the MeshReadResult::format to report.
  MeshReadResult finish(const char* format) const;

 private:
  std::vector<double> coordinates_;
  std::vector<int> corners_;        // all polygons' corners, concatenated
  std::vector<int> corner_counts_;  // corners per polygon, in file order
  int polygons_triangulated_ = 0;
};

// The checks every format shares once the file is parsed: at least one vertex and one face.
void require_vertices_and_faces(const MeshBuilder& builder, const ErrorReporter& errors);

// At most `declared`, and at most what `available_bytes` can hold at `min_bytes_each`.
inline size_t capped_reservation(long long declared, size_t available_bytes,
                                 size_t min_bytes_each) {
  return static_cast<size_t>(
      std::min<long long>(declared, static_cast<long long>(available_bytes / min_bytes_each)));
}

}  // namespace rsym::mesh_reading
