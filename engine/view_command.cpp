#include "engine/view_command.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/cli_help.h"
#include "engine/command_errors.h"
#include "engine/detect_parameters.h"
#include "engine/exit_codes.h"
#include "engine/interrupt.h"
#include "engine/vertex_fields.h"
#include "io/output_file.h"
#include "io/result_reader.h"
#include "io/text_file.h"
#include "kernels/errors.h"
#include "kernels/slippage_analysis.h"

namespace rsym {
namespace {

constexpr const char* kDataMarker = "/*@RSYM_DATA@*/null";

// Standard base64 (RFC 4648, with padding) of `size` bytes.
std::string base64(const void* data, std::size_t size) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const unsigned a = bytes[i], b = i + 1 < size ? bytes[i + 1] : 0, c = i + 2 < size ? bytes[i + 2] : 0;
    const unsigned triple = a << 16 | b << 8 | c;
    out += kAlphabet[triple >> 18 & 63];
    out += kAlphabet[triple >> 12 & 63];
    out += i + 1 < size ? kAlphabet[triple >> 6 & 63] : '=';
    out += i + 2 < size ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

// The bytes of a typed array, which the page reads as the same type (both little-endian).
template <class T>
std::string base64_of(const std::vector<T>& values) {
  return base64(values.data(), values.size() * sizeof(T));
}

// `text` as a JSON string that is also safe inside an HTML <script> (no "</script>").
std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || ch == '<' || ch == '>' || ch == '&') {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", c);
      out += escape;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

// A double as a JavaScript number literal that reads back to the same value.
std::string js_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// The data object the page reads as RSYM_DATA (fields documented in engine/view_page.html).
std::string data_object(const ResultFileReader& file) {
  const ResultsMesh results = read_results_mesh(file);
  const TriangleMesh& mesh = results.mesh;
  const int num_v = mesh.num_vertices(), num_f = mesh.num_faces();
  const int num_s = static_cast<int>(results.sample_vertex.size());

  std::vector<float> vertices(3 * static_cast<std::size_t>(num_v));
  for (int v = 0; v < num_v; ++v)
    for (int k = 0; k < 3; ++k) vertices[3 * v + k] = static_cast<float>(mesh.vertices(v, k));
  std::vector<std::uint32_t> faces(3 * static_cast<std::size_t>(num_f));
  for (int f = 0; f < num_f; ++f)
    for (int k = 0; k < 3; ++k) faces[3 * f + k] = static_cast<std::uint32_t>(mesh.faces(f, k));

  const ResultSlippage& slippage = file.slippage();
  if (slippage.eigenvalues.rows() != num_s)
    throw InvalidInputException(file.path() + ": /slippage/eigenvalues has " +
                                std::to_string(slippage.eigenvalues.rows()) + " rows for " + std::to_string(num_s) +
                                " samples");
  // The three smallest per sample; NaN where the file keeps fewer (it never counts as <= T).
  std::vector<double> eigenvalues(3 * static_cast<std::size_t>(num_s), std::numeric_limits<double>::quiet_NaN());
  const int num_mu = std::min<int>(3, static_cast<int>(slippage.eigenvalues.cols()));
  for (int s = 0; s < num_s; ++s)
    for (int k = 0; k < num_mu; ++k) eigenvalues[3 * s + k] = slippage.eigenvalues(s, k);
  // Files without the attribute (hand-made ones) start at the default stretch rule for the
  // nominal spacing s.
  const DetectParameters defaults;
  const double threshold = slippage.threshold
                               ? *slippage.threshold
                               : slippage_threshold_for_stretch(defaults.epsilon_factor * file.header().sample_spacing,
                                                                file.header().radius, defaults.slippage_slide_length);

  std::vector<double> embedding;
  int embedding_columns = 0;
  if (file.has_embedding()) {
    const Eigen::MatrixXd& coordinates = file.embedding().coordinates;
    if (coordinates.rows() != num_s)
      throw InvalidInputException(file.path() + ": /sfe/embedding has " + std::to_string(coordinates.rows()) +
                                  " rows for " + std::to_string(num_s) + " samples");
    embedding_columns = static_cast<int>(coordinates.cols());
    embedding.resize(static_cast<std::size_t>(num_s) * embedding_columns);
    for (int s = 0; s < num_s; ++s)
      for (int k = 0; k < embedding_columns; ++k) embedding[s * embedding_columns + k] = coordinates(s, k);
  }

  std::vector<std::int32_t> pairs;
  std::vector<double> maps;
  if (file.has_discrete()) {
    const ResultDiscrete& discrete = file.discrete();
    // The page takes the tables as rows: (sample, image, map) per pair and the six columns of
    // /discrete/maps per map.
    const SymmetricPairTable& p = discrete.pairs;
    for (std::size_t k = 0; k < p.size(); ++k) pairs.insert(pairs.end(), {p.sample[k], p.image[k], p.map[k]});
    const GrownMapTable& m = discrete.maps;
    for (std::size_t k = 0; k < m.size(); ++k)
      maps.insert(maps.end(), {double(m.source_sample[k]), double(m.target_sample[k]), m.angle[k],
                               double(m.orientation[k]), double(m.region_size[k]), m.max_stretch[k]});
  }

  const std::string& input = file.header().input_path;
  const std::string name = std::filesystem::path(input.empty() ? file.path() : input).filename().string();
  const std::vector<std::int32_t> vertex_sample(results.vertex_sample.begin(), results.vertex_sample.end());
  const std::vector<std::int32_t> sample_vertex(results.sample_vertex.begin(), results.sample_vertex.end());
  std::string data = "{\n";
  data += "  name: " + json_string(name) + ",\n";
  data += "  threshold: " + js_number(threshold) + ",\n";
  data += "  vertices: \"" + base64_of(vertices) + "\",\n";
  data += "  faces: \"" + base64_of(faces) + "\",\n";
  data += "  vertexSample: \"" + base64_of(vertex_sample) + "\",\n";
  data += "  sampleVertex: \"" + base64_of(sample_vertex) + "\",\n";
  data += "  eigenvalues: \"" + base64_of(eigenvalues) + "\",\n";
  data += "  embeddingColumns: " + std::to_string(embedding_columns) + ",\n";
  data += "  embedding: \"" + base64_of(embedding) + "\",\n";
  data += "  pairs: \"" + base64_of(pairs) + "\",\n";
  data += "  maps: \"" + base64_of(maps) + "\"\n}";
  return data;
}

}  // namespace

std::string view_page(const ResultFileReader& file) {
  std::string page = kViewPageTemplate;
  const std::size_t at = page.find(kDataMarker);
  if (at == std::string::npos) throw std::logic_error("engine/view_page.html has no data marker");
  return page.replace(at, std::strlen(kDataMarker), data_object(file));
}

void add_view_command(CLI::App& app, ViewCommand& view) {
  CLI::App* command = app.add_subcommand(
      "view", "Write a self-contained HTML page to explore a results file in a browser (WebGL, offline)");
  command->add_option("results", view.results_path, "rsym results file (.h5)")->required();
  add_scale_option(*command, view.scale);
  command->add_option("-o,--output", view.output_path, "output HTML page (written as OUT.tmp.<pid>.<random>, then renamed)")
      ->required();
  set_help_examples(*command, {{"rsym view cat0.h5 -o cat0.html", "then open cat0.html in a browser"}});
  view.command = command;
}

int run_view_command(const ViewCommand& view) {
  install_exit_on_interrupt(view.output_path);
  return run_reporting_errors([&] {
    check_output_is_not_input(view.output_path, {view.results_path});
    const ResultFileReader file(view.results_path, view.scale);
    const std::string page = view_page(file);
    write_text_file_atomic(view.output_path, page);
    const TriangleMesh& mesh = file.mesh().mesh;
    std::printf("wrote %s: %d vertices, %d faces, %zu samples, %.1f MB\n", view.output_path.c_str(),
                mesh.num_vertices(), mesh.num_faces(), file.samples().vertex.size(), page.size() / 1e6);
    return static_cast<int>(kExitSuccess);
  });
}

}  // namespace rsym
