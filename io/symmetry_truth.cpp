#include "io/symmetry_truth.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "kernels/errors.h"

namespace rsym {
namespace {

// The lines of a text file (without their '\n' or '\r\n').
std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInputException(path + ": cannot open the ground-truth file");
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  if (in.bad()) throw InvalidInputException(path + ": read error");
  return lines;
}

std::vector<std::string> tokens_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> tokens;
  std::string token;
  while (in >> token) tokens.push_back(token);
  return tokens;
}

[[noreturn]] void fail_at(const std::string& path, std::size_t line_index, const std::string& problem) {
  throw InvalidInputException(path + ":" + std::to_string(line_index + 1) + ": " + problem);
}

// An index written as an integer or as an integer-valued real ("6.1000000e+01"), checked to
// lie in [lowest, lowest + count).
long parse_index(const std::string& token, long lowest, long count, const char* what, const std::string& path,
                 std::size_t line_index) {
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0' || errno == ERANGE || value != std::floor(value))
    fail_at(path, line_index, std::string("'") + token + "' is not a " + what);
  if (value < lowest || value >= static_cast<double>(lowest + count))
    fail_at(path, line_index, std::string(what) + " " + token + " out of range [" + std::to_string(lowest) + ", " +
                                  std::to_string(lowest + count - 1) + "]");
  return static_cast<long>(value);
}

void add_pair(SymmetryTruth& truth, long x, long image) {
  if (x == image) ++truth.fixed_points;
  else truth.pairs.push_back({static_cast<int>(x), static_cast<int>(image)});
}

bool is_blank(const std::string& line) { return line.find_first_not_of(" \t") == std::string::npos; }

// One 1-based vertex id per non-blank line (tosca .vts), with the line each came from.
std::vector<std::pair<long, std::size_t>> read_vertex_list(const std::string& path, long num_vertices) {
  const std::vector<std::string> lines = read_lines(path);
  std::vector<std::pair<long, std::size_t>> ids;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::vector<std::string> tokens = tokens_of(lines[i]);
    if (tokens.empty()) continue;
    if (tokens.size() != 1) fail_at(path, i, "expected one vertex id, found " + std::to_string(tokens.size()) + " values");
    ids.push_back({parse_index(tokens[0], 1, num_vertices, "1-based vertex id", path, i) - 1, i});
  }
  return ids;
}

SymmetryTruth read_tosca(const std::vector<std::string>& files, long num_vertices) {
  const auto sources = read_vertex_list(files[0], num_vertices);
  const auto images = read_vertex_list(files[1], num_vertices);
  if (sources.size() != images.size())
    throw InvalidInputException(files[1] + ": " + std::to_string(images.size()) + " vertex ids, but " + files[0] +
                                " has " + std::to_string(sources.size()));
  SymmetryTruth truth;
  for (std::size_t k = 0; k < sources.size(); ++k) add_pair(truth, sources[k].first, images[k].first);
  return truth;
}

SymmetryTruth read_landmark_orbits(const std::vector<std::string>& files, long num_vertices) {
  const std::string& landmark_path = files[0];
  const std::string& orbit_path = files[1];
  std::vector<long> landmark_vertex;
  const std::vector<std::string> landmark_lines = read_lines(landmark_path);
  for (std::size_t i = 0; i < landmark_lines.size(); ++i) {
    const std::vector<std::string> tokens = tokens_of(landmark_lines[i]);
    if (tokens.empty()) continue;
    landmark_vertex.push_back(parse_index(tokens[0], 0, num_vertices, "0-based vertex id", landmark_path, i));
  }
  if (landmark_vertex.empty()) throw InvalidInputException(landmark_path + ": no landmarks");

  SymmetryTruth truth;
  const std::vector<std::string> orbit_lines = read_lines(orbit_path);
  std::size_t i = 0;
  while (i < orbit_lines.size() && is_blank(orbit_lines[i])) ++i;
  long orbits = 0;
  for (; i < orbit_lines.size() && !is_blank(orbit_lines[i]); ++i) {
    std::vector<long> orbit;
    for (const std::string& token : tokens_of(orbit_lines[i]))
      orbit.push_back(parse_index(token, 0, static_cast<long>(landmark_vertex.size()), "landmark index", orbit_path, i));
    for (long a : orbit)
      for (long b : orbit)
        if (a != b) add_pair(truth, landmark_vertex[a], landmark_vertex[b]);
    ++orbits;
  }
  if (orbits == 0) throw InvalidInputException(orbit_path + ": no orbit lines");
  return truth;
}

SymmetryTruth read_involution(const std::vector<std::string>& files, long num_vertices) {
  const std::string& path = files[0];
  const std::vector<std::string> lines = read_lines(path);
  SymmetryTruth truth;
  long entries = 0;
  for (std::size_t i = 0; i < lines.size(); ++i)
    for (const std::string& token : tokens_of(lines[i])) {
      if (entries == num_vertices)
        fail_at(path, i, "more than " + std::to_string(num_vertices) + " entries (the mesh's vertex count)");
      add_pair(truth, entries, parse_index(token, 1, num_vertices, "1-based vertex id", path, i) - 1);
      ++entries;
    }
  if (entries != num_vertices)
    throw InvalidInputException(path + ": " + std::to_string(entries) + " entries, but the mesh has " +
                                std::to_string(num_vertices) + " vertices");
  return truth;
}

}  // namespace

int symmetry_truth_file_count(const std::string& format) {
  if (format == "tosca-sym" || format == "landmark-orbits") return 2;
  if (format == "involution") return 1;
  return 0;
}

SymmetryTruth read_symmetry_truth(const std::string& format, const std::vector<std::string>& files,
                                  long num_input_vertices) {
  const int file_count = symmetry_truth_file_count(format);
  if (file_count == 0)
    throw InvalidInputException("unknown truth format '" + format + "' (tosca-sym, landmark-orbits, involution)");
  if (files.size() != static_cast<std::size_t>(file_count))
    throw InvalidInputException("truth format " + format + " takes " + std::to_string(file_count) + " file(s), got " +
                                std::to_string(files.size()));
  if (format == "tosca-sym") return read_tosca(files, num_input_vertices);
  if (format == "landmark-orbits") return read_landmark_orbits(files, num_input_vertices);
  return read_involution(files, num_input_vertices);
}

}  // namespace rsym
