#include "engine/vertex_fields.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "kernels/disk_images.h"
#include "kernels/errors.h"
#include "kernels/halfedge_mesh.h"
#include "kernels/nearest_sample.h"
#include "kernels/symmetry_factored_embedding.h"

namespace rsym {
namespace {

// The q-quantile (0 < q <= 1) of the finite values (lower order statistic); 0 if none.
double quantile_of_finite(const Eigen::VectorXd& values, double q) {
  std::vector<double> finite;
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (std::isfinite(values[i])) finite.push_back(values[i]);
  if (finite.empty()) return 0;
  const std::size_t k = static_cast<std::size_t>(std::floor(std::clamp(q, 0.0, 1.0) * (finite.size() - 1)));
  std::nth_element(finite.begin(), finite.begin() + k, finite.end());
  return finite[k];
}

}  // namespace

ResultsMesh read_results_mesh(const ResultFileReader& file) {
  ResultsMesh out;
  out.mesh = file.mesh().mesh;
  out.sample_vertex = file.samples().vertex;
  out.vertex_sample = nearest_sample_of_vertex(HalfedgeMesh(out.mesh), out.sample_vertex);
  return out;
}

std::vector<Rgb> spread_to_vertices(const ResultsMesh& results, const std::vector<Rgb>& sample_colours) {
  std::vector<Rgb> colours(results.vertex_sample.size(), kNoSampleColour);
  for (std::size_t v = 0; v < colours.size(); ++v)
    if (results.vertex_sample[v] >= 0) colours[v] = sample_colours.at(results.vertex_sample[v]);
  return colours;
}

std::vector<Rgb> slippability_colours(const std::vector<std::uint8_t>& classes) {
  std::vector<Rgb> colours(classes.size());
  for (std::size_t i = 0; i < classes.size(); ++i) colours[i] = kSlippabilityColours[std::min<int>(classes[i], 3)];
  return colours;
}

Rgb distance_colour(double t) {
  static constexpr Rgb kStops[] = {{30, 60, 220}, {40, 200, 230}, {50, 190, 60}, {240, 220, 40}, {220, 30, 30}};
  constexpr int kSegments = 4;
  if (!(t > 0)) return kStops[0];  // also NaN
  if (t >= 1) return kStops[kSegments];
  const double position = t * kSegments;
  const int segment = std::min(kSegments - 1, static_cast<int>(position));
  return mix(kStops[segment], kStops[segment + 1], position - segment);
}

std::vector<std::uint8_t> rgb_bytes(const std::vector<Rgb>& colours) {
  std::vector<std::uint8_t> bytes;
  bytes.reserve(3 * colours.size());
  for (const Rgb& c : colours) bytes.insert(bytes.end(), {c.r, c.g, c.b});
  return bytes;
}

int checked_from_vertex(const ResultFileReader& file, const ResultsMesh& results, int vertex) {
  if (vertex < 0 || vertex >= results.mesh.num_vertices())
    throw InvalidInputException(file.path() + ": --from vertex " + std::to_string(vertex) + " is outside the " +
                                std::to_string(results.mesh.num_vertices()) + " processed-mesh vertices");
  const int sample = results.vertex_sample[vertex];
  if (sample < 0)
    throw InvalidInputException(file.path() + ": --from vertex " + std::to_string(vertex) +
                                " lies in a component without samples");
  return sample;
}

void add_scale_option(CLI::App& command, int& scale) {
  command.add_option("--scale", scale,
                     "the scale to read from a file of several (rsym detect --radius-fraction 0.1,0.2,0.3): 0 is the "
                     "first radius fraction given, 1 the second, ...")
      ->check(CLI::Range(0, 999))
      ->capture_default_str();
}

void add_from_vertex_options(CLI::App& command, FromVertexOption& from, const std::string& from_help) {
  CLI::Option* processed = command.add_option("--from", from.processed_vertex, from_help)->check(CLI::NonNegativeNumber);
  command
      .add_option("--from-input", from.input_vertex,
                  "like --from, but a vertex index of the input mesh file (mapped to the nearest processed vertex)")
      ->check(CLI::NonNegativeNumber)
      ->excludes(processed);
}

int resolve_from_vertex(const ResultFileReader& file, const FromVertexOption& from) {
  if (from.input_vertex < 0) return from.processed_vertex;
  const std::vector<int>& map = file.mesh().nearest_processed_vertex;
  if (from.input_vertex >= static_cast<int>(map.size()))
    throw InvalidInputException(file.path() + ": --from-input vertex " + std::to_string(from.input_vertex) +
                                " is outside the input mesh's " + std::to_string(map.size()) + " vertices");
  return map[from.input_vertex];
}

const std::vector<int>& checked_input_vertex(const ResultFileReader& file) {
  const ResultMesh& mesh = file.mesh();
  const std::vector<int>& input_vertex = mesh.input_vertex;
  const int num_input = static_cast<int>(mesh.nearest_processed_vertex.size());
  if (input_vertex.size() != static_cast<std::size_t>(mesh.mesh.num_vertices()))
    throw InvalidInputException(file.path() + ": /mesh/input_vertex has " + std::to_string(input_vertex.size()) +
                                " entries for " + std::to_string(mesh.mesh.num_vertices()) + " vertices");
  for (std::size_t v = 0; v < input_vertex.size(); ++v)
    if (input_vertex[v] < 0 || input_vertex[v] >= num_input)
      throw InvalidInputException(file.path() + ": /mesh/input_vertex entry " + std::to_string(v) + " is " +
                                  std::to_string(input_vertex[v]) + ", outside [0, " + std::to_string(num_input) +
                                  ")");
  return input_vertex;
}

InputUnitsMesh input_units_mesh(const ResultFileReader& file) {
  const std::vector<int>& input_vertex = checked_input_vertex(file);
  const ResultMesh& processed = file.mesh();
  const int num_v = processed.mesh.num_vertices();
  const int num_input = static_cast<int>(processed.nearest_processed_vertex.size());
  // A bijection: as many input as processed vertices and no input vertex hit twice.
  bool bijection = num_input == num_v;
  std::vector<char> hit(num_input, 0);
  for (int v = 0; bijection && v < num_v; ++v) {
    bijection = !hit[input_vertex[v]];
    hit[input_vertex[v]] = 1;
  }
  InputUnitsMesh out;
  out.on_input_ids = bijection;
  out.mesh.faces = processed.mesh.faces;
  if (bijection) {
    out.processed_vertex.resize(num_v);
    for (int v = 0; v < num_v; ++v) out.processed_vertex[input_vertex[v]] = v;
    for (int f = 0; f < out.mesh.num_faces(); ++f)
      for (int c = 0; c < 3; ++c) out.mesh.faces(f, c) = input_vertex[processed.mesh.faces(f, c)];
  } else {
    out.processed_vertex.resize(num_v);
    for (int v = 0; v < num_v; ++v) out.processed_vertex[v] = v;
  }
  const double scale = file.header().area_scale;
  out.mesh.vertices.resize(num_v, 3);
  out.input_vertex.resize(num_v);
  for (int u = 0; u < num_v; ++u) {
    const int v = out.processed_vertex[u];
    out.mesh.vertices.row(u) = processed.mesh.vertices.row(v) / scale;
    out.input_vertex[u] = input_vertex[v];
  }
  return out;
}

std::vector<int> sample_image_counts(const ResultFileReader& file, int num_samples) {
  std::vector<int> counts(num_samples, 0);
  if (!file.has_discrete()) return counts;
  const SymmetricPairTable& pairs = file.discrete().pairs;
  std::vector<std::pair<int, int>> distinct;
  distinct.reserve(pairs.size());
  for (std::size_t p = 0; p < pairs.size(); ++p) distinct.emplace_back(pairs.sample[p], pairs.image[p]);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  for (const auto& [sample, image] : distinct)
    if (sample >= 0 && sample < num_samples) ++counts[sample];
  return counts;
}

std::vector<std::vector<int>> sample_disk_images(const ResultFileReader& file, const std::vector<int>& queries) {
  if (!file.has_discrete() || file.discrete().pairs.size() == 0) return std::vector<std::vector<int>>(queries.size());
  const ResultDiscrete& discrete = file.discrete();
  DiskImageOptions options;
  options.radius = file.header().radius;
  try {
    return mapped_disk_images(read_geodesic_table(file), discrete.pairs.sample, discrete.pairs.image,
                              discrete.pairs.map, discrete.maps.orientation, queries, options);
  } catch (const std::invalid_argument& error) {  // a radius, map id or orientation the file gets wrong
    throw InvalidInputException(file.path() + ": " + error.what());
  }
}

std::vector<std::array<int, 2>> input_vertex_disk_images(const ResultFileReader& file) {
  std::vector<std::array<int, 2>> rows;
  if (!file.has_discrete()) return rows;
  const ResultsMesh results = read_results_mesh(file);
  const std::vector<int>& input_vertex = checked_input_vertex(file);
  const std::vector<int>& nearest_processed = file.mesh().nearest_processed_vertex;
  std::vector<int> every_sample(results.sample_vertex.size());
  for (std::size_t s = 0; s < every_sample.size(); ++s) every_sample[s] = static_cast<int>(s);
  const std::vector<std::vector<int>> images = sample_disk_images(file, every_sample);
  for (std::size_t u = 0; u < nearest_processed.size(); ++u) {
    const int sample = results.vertex_sample[static_cast<std::size_t>(nearest_processed[u])];
    if (sample < 0) continue;
    for (const int y : images[static_cast<std::size_t>(sample)])
      rows.push_back({static_cast<int>(u), input_vertex[static_cast<std::size_t>(results.sample_vertex[static_cast<std::size_t>(y)])]});
  }
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  return rows;
}

std::vector<std::array<int, 3>> input_vertex_pairs(const ResultFileReader& file) {
  std::vector<std::array<int, 3>> rows;
  if (!file.has_discrete()) return rows;
  const std::vector<int>& input_vertex = checked_input_vertex(file);
  const std::vector<int>& sample_vertex = file.samples().vertex;
  const SymmetricPairTable& pairs = file.discrete().pairs;
  rows.reserve(pairs.size());
  for (std::size_t p = 0; p < pairs.size(); ++p)
    rows.push_back({input_vertex[sample_vertex[pairs.sample[p]]], input_vertex[sample_vertex[pairs.image[p]]],
                    pairs.map[p]});
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  return rows;
}

Eigen::VectorXd sfe_distances_from_vertex(const ResultFileReader& file, const ResultsMesh& results, int from_vertex) {
  SymmetryFactoredEmbedding embedding;
  embedding.coordinates = file.embedding().coordinates;
  const int from_sample = checked_from_vertex(file, results, from_vertex);
  return sfe_distance_from(embedding, from_sample);
}

SfeDistanceColours sfe_distance_colours(const ResultFileReader& file, const ResultsMesh& results, int from_vertex,
                                        double clip_quantile) {
  const Eigen::VectorXd distance = sfe_distances_from_vertex(file, results, from_vertex);
  const double largest = quantile_of_finite(distance, 1.0);
  SfeDistanceColours out;
  out.maximum = quantile_of_finite(distance, clip_quantile);
  if (!(out.maximum > 0)) out.maximum = largest;  // most samples at distance 0
  if (!(out.maximum > 0)) out.maximum = 1;        // every sample at distance 0: all blue
  out.clipped = largest > out.maximum;
  out.sample_colours.resize(distance.size());
  for (Eigen::Index i = 0; i < distance.size(); ++i)
    out.sample_colours[i] = std::isfinite(distance[i]) ? distance_colour(distance[i] / out.maximum) : kNoSampleColour;
  return out;
}

}  // namespace rsym
