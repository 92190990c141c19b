#include "engine/dataset_manifest.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fnmatch.h>

#include "engine/detect_options.h"

namespace rsym {
namespace {

namespace fs = std::filesystem;

bool is_safe_name(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '+' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  return parts;
}

}  // namespace

DatasetManifest read_dataset_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ManifestException(path + ": cannot read (" + std::strerror(errno) + ")");
  DatasetManifest manifest;
  manifest.path = path;
  manifest.default_data_root = default_data_root(path);
  std::set<std::string> seen;
  std::string text;
  int line_number = 0;
  while (std::getline(in, text)) {
    ++line_number;
    const std::string where = path + ":" + std::to_string(line_number) + ": ";
    const std::size_t comment = text.find('#');
    if (comment != std::string::npos) text.erase(comment);
    std::istringstream words(text);
    std::vector<std::string> columns;
    for (std::string word; words >> word;) columns.push_back(word);
    if (columns.empty()) continue;
    if (columns.size() < 5)
      throw ManifestException(where + "expected 'set shape mesh truth_format truth_files [key=value ...]', got " +
                              std::to_string(columns.size()) + " column(s)");
    ManifestEntry entry;
    entry.set = columns[0];
    entry.shape = columns[1];
    entry.mesh_path = columns[2];
    entry.line = line_number;
    if (!is_safe_name(entry.set))
      throw ManifestException(where + "set name '" + entry.set + "' must be [A-Za-z0-9_.+-] and not start with '.'");
    if (!is_safe_name(entry.shape))
      throw ManifestException(where + "shape name '" + entry.shape + "' must be [A-Za-z0-9_.+-] and not start with '.'");
    if (!seen.insert(entry.key()).second)
      throw ManifestException(where + "duplicate shape " + entry.key());
    if ((columns[3] == "-") != (columns[4] == "-"))
      throw ManifestException(where + "truth_format and truth_files must both be '-' or both be given");
    if (columns[3] != "-") {
      entry.truth_format = columns[3];
      for (const std::string& file : split(columns[4], ',')) {
        if (file.empty()) throw ManifestException(where + "empty name in truth file list '" + columns[4] + "'");
        entry.truth_files.push_back(file);
      }
    }
    DetectParameters check;
    for (std::size_t c = 5; c < columns.size(); ++c) {
      const std::size_t equals = columns[c].find('=');
      if (equals == std::string::npos || equals == 0)
        throw ManifestException(where + "expected key=value, got '" + columns[c] + "'");
      const std::string key = columns[c].substr(0, equals), value = columns[c].substr(equals + 1);
      try {
        apply_parameter_override(check, key, value);
      } catch (const std::invalid_argument& e) {
        throw ManifestException(where + e.what());
      }
      entry.overrides.emplace_back(key, value);
    }
    manifest.entries.push_back(std::move(entry));
  }
  if (in.bad()) throw ManifestException(path + ": read error");
  return manifest;
}

DetectParameters entry_parameters(const ManifestEntry& entry, const DetectParameters& base) {
  DetectParameters parameters = base;
  for (const auto& [key, value] : entry.overrides) apply_parameter_override(parameters, key, value);
  return parameters;
}

std::string default_data_root(const std::string& manifest_path) {
  fs::path directory = fs::path(manifest_path).parent_path();
  if (directory.empty()) directory = ".";
  const fs::path shared = directory / ".." / "shared" / "datasets";
  std::error_code error;
  if (fs::is_directory(shared, error)) return shared.lexically_normal().string();
  return directory.string();
}

std::string resolve_data_path(const std::string& data_root, const std::string& path) {
  if (fs::path(path).is_absolute()) return path;
  return (fs::path(data_root) / path).string();
}

std::vector<const ManifestEntry*> select_manifest_entries(const DatasetManifest& manifest,
                                                          const std::string& only) {
  std::vector<const ManifestEntry*> selected;
  for (const ManifestEntry& entry : manifest.entries)
    if (only.empty() || fnmatch(only.c_str(), entry.key().c_str(), 0) == 0) selected.push_back(&entry);
  return selected;
}

}  // namespace rsym
