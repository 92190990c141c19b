#include "engine/vertex_fields.h"

#include <algorithm>
#include <cmath>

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

SfeDistanceColours sfe_distance_colours(const ResultFileReader& file, const ResultsMesh& results, int from_vertex,
                                        double clip_quantile) {
  SymmetryFactoredEmbedding embedding;
  embedding.coordinates = file.embedding().coordinates;
  const int from_sample = checked_from_vertex(file, results, from_vertex);
  const Eigen::VectorXd distance = sfe_distance_from(embedding, from_sample);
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
