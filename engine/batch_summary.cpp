#include "engine/batch_summary.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <sys/resource.h>

#include "io/result_file.h"
#include "io/result_reader.h"

namespace rsym {
namespace {

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
          out += escaped;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

// Builds {"key": value, ...} in insertion order; values are JSON text.
class JsonObject {
 public:
  JsonObject& raw(const std::string& key, const std::string& json) {
    text_ += (text_.empty() ? "{" : ", ") + json_string(key) + ": " + json;
    return *this;
  }
  JsonObject& string(const std::string& key, const std::string& value) { return raw(key, json_string(value)); }
  JsonObject& string_or_null(const std::string& key, const std::string& value) {
    return raw(key, value.empty() ? "null" : json_string(value));
  }
  JsonObject& number(const std::string& key, double value) { return raw(key, json_number(value)); }
  JsonObject& integer(const std::string& key, long long value) { return raw(key, std::to_string(value)); }
  std::string str() const { return text_.empty() ? "{}" : text_ + "}"; }

 private:
  std::string text_;
};

// The fields every record starts with, in the order parse_summary_key() expects.
JsonObject record_head(const SummaryContext& context, const std::string& status,
                       const std::string& finished_utc) {
  JsonObject record;
  record.string("set", context.set).string("shape", context.shape).string("status", status);
  record.string("finished_utc", finished_utc).string("mesh", context.mesh_path);
  return record;
}

std::string class_counts_json(const std::array<long long, 4>& classes) {
  return "[" + std::to_string(classes[0]) + ", " + std::to_string(classes[1]) + ", " +
         std::to_string(classes[2]) + ", " + std::to_string(classes[3]) + "]";
}

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

// The value of the first "key": "..." in `line` (our records never put a key's pattern inside
// an earlier string: quotes inside strings are escaped).
std::optional<std::string> string_field(const std::string& line, const std::string& key) {
  const std::string pattern = "\"" + key + "\": \"";
  const std::size_t at = line.find(pattern);
  if (at == std::string::npos) return std::nullopt;
  std::string value;
  for (std::size_t i = at + pattern.size(); i < line.size(); ++i) {
    if (line[i] == '"') return value;
    if (line[i] == '\\') {
      if (++i == line.size()) return std::nullopt;
      const char c = line[i];
      value += c == 'n' ? '\n' : c == 't' ? '\t' : c == 'r' ? '\r' : c;  // \uXXXX is not in names
    } else {
      value += line[i];
    }
  }
  return std::nullopt;
}

}  // namespace

const char* status_name(ShapeStatus status) {
  switch (status) {
    case ShapeStatus::kDone: return "done";
    case ShapeStatus::kInvalidInput: return "invalid_input";
    case ShapeStatus::kOutputFailed: return "output_failed";
    case ShapeStatus::kSolverFailed: return "solver_failed";
    case ShapeStatus::kCancelled: return "cancelled";
    case ShapeStatus::kRunning: break;
  }
  return "running";
}

namespace {

// "counts" of a record: scale 0's, and with several scales "scales": every scale's radius
// fraction and counts (docs/BATCH.md).
void add_scale_counts(JsonObject& record, const std::vector<double>& fractions, const std::vector<std::string>& counts) {
  record.raw("counts", counts.front());
  if (counts.size() < 2) return;
  std::string scales = "[";
  for (std::size_t k = 0; k < counts.size(); ++k) {
    JsonObject scale;
    scale.number("radius_fraction", k < fractions.size() ? fractions[k] : NAN).raw("counts", counts[k]);
    scales += (k ? ", " : "") + scale.str();
  }
  record.raw("scales", scales + "]");
}

// The run's parameters as scale 0 has them (a several-scale run's job moves on to each scale's).
std::string first_scale_parameters_json(const DetectParameters& parameters) {
  DetectParameters first = parameters;
  first.radius_fraction = parameters.scales().front();
  return first.to_json();
}

}  // namespace

std::string scale_counts_json(const ShapeState& shape) {
  std::array<long long, 4> classes{};
  for (std::uint8_t t : shape.slippability) ++classes[std::min<int>(t, 3)];
  JsonObject counts;
  counts.integer("input_vertices", static_cast<long long>(shape.prepared.nearest_processed_vertex.size()))
      .integer("vertices", shape.prepared.mesh.num_vertices())
      .integer("faces", shape.prepared.mesh.num_faces())
      .integer("samples", static_cast<long long>(shape.samples.sample_vertex.size()))
      .integer("table_entries", shape.table_entries)
      .raw("slippability", class_counts_json(classes));
  JsonObject discrete;
  for (const auto& [name, value] : discrete_counts(shape)) discrete.integer(name, value);
  counts.raw("discrete", discrete.str());
  return counts.str();
}

std::string summary_record_json(const ShapeState& shape, const SummaryContext& context,
                                const std::vector<std::string>& scale_counts) {
  const ShapeStatus status = shape.status();
  JsonObject record = record_head(context, status_name(status), utc_timestamp());
  record.raw("output", status == ShapeStatus::kDone ? json_string(context.output) : "null");
  record.string_or_null("error", shape.error());
  record.string_or_null("input_sha256", shape.input_sha256);
  record.raw("parameters", first_scale_parameters_json(shape.job.parameters));

  JsonObject seconds;
  double total = 0;
  for (int s = 0; s < kNumStages; ++s) {
    seconds.number(stage_name(s), shape.stage_seconds[s]);
    total += shape.stage_seconds[s];
  }
  seconds.number("total", total);
  record.raw("seconds", seconds.str());

  add_scale_counts(record, shape.job.parameters.scales(),
                   scale_counts.empty() ? std::vector<std::string>{scale_counts_json(shape)} : scale_counts);

  std::string warnings = "[";
  for (std::size_t i = 0; i < shape.warnings.size(); ++i)
    warnings += (i ? ", " : "") + json_string(shape.warnings[i]);
  record.raw("warnings", warnings + "]");
  record.number("peak_rss_mb", peak_rss_mb());
  return record.str();
}

std::string summary_record_from_file(const std::string& results_file, const SummaryContext& context) {
  const ResultFileReader root(results_file);
  const ResultHeader& header = root.header();
  JsonObject record = record_head(context, kStatusSkippedResume, header.created_utc);
  record.string("output", context.output);
  record.raw("error", "null");
  record.string("input_sha256", header.input_sha256);
  record.raw("parameters", header.parameters_json);
  record.raw("seconds", "null");

  std::vector<double> fractions;
  std::vector<std::string> scale_counts;
  for (int scale = 0; scale < root.scale_count(); ++scale) {
    const ResultFileReader file(results_file, scale);
    fractions.push_back(parameters_from_json(file.header().parameters_json).radius_fraction);
    const ResultSizes sizes = file.sizes();
    std::array<long long, 4> classes{};
    for (std::uint8_t t : file.slippage().slippability) ++classes[std::min<int>(t, 3)];
    JsonObject counts;
    counts.integer("input_vertices", sizes.input_vertices)
        .integer("vertices", sizes.vertices)
        .integer("faces", sizes.faces)
        .integer("samples", sizes.samples)
        .integer("table_entries", sizes.table_entries)
        .raw("slippability", class_counts_json(classes));
    JsonObject discrete;
    for (const auto& [name, value] : discrete_counts(ShapeState(ShapeJob{})))
      if (const std::optional<std::int64_t> stored = file.discrete_count(name)) discrete.integer(name, *stored);
    counts.raw("discrete", discrete.str());
    scale_counts.push_back(counts.str());
  }
  add_scale_counts(record, fractions, scale_counts);
  record.raw("warnings", "[]");
  record.raw("peak_rss_mb", "null");
  return record.str();
}

std::optional<SummaryKey> parse_summary_key(const std::string& line) {
  if (line.size() < 2 || line.front() != '{' || line.back() != '}') return std::nullopt;
  const auto set = string_field(line, "set"), shape = string_field(line, "shape");
  const auto status = string_field(line, "status"), finished = string_field(line, "finished_utc");
  if (!set || !shape || !status || !finished) return std::nullopt;
  return SummaryKey{*set, *shape, *status, *finished};
}

}  // namespace rsym
