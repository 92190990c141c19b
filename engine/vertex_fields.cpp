#include "engine/vertex_fields.h"

#include <algorithm>
#include <cmath>

#include "kernels/errors.h"
#include "kernels/halfedge_mesh.h"
#include "kernels/nearest_sample.h"

namespace rsym {
namespace {

void require_columns(const Hdf5Reader& file, const std::string& dataset, std::size_t columns) {
  const std::vector<std::size_t> shape = file.shape(dataset);
  if (shape.size() != 2 || shape[1] != columns)
    throw InvalidInputException(file.path() + ": " + dataset + " is not an N x " + std::to_string(columns) +
                                " dataset");
}

}  // namespace

ResultsMesh read_results_mesh(const Hdf5Reader& file) {
  require_columns(file, "/mesh/vertices", 3);
  require_columns(file, "/mesh/faces", 3);
  const std::vector<double> vertices = file.read<double>("/mesh/vertices");
  const std::vector<std::int32_t> faces = file.read<std::int32_t>("/mesh/faces");
  ResultsMesh out;
  out.mesh.vertices = Eigen::Map<const VertexMatrix>(vertices.data(), vertices.size() / 3, 3);
  out.mesh.faces = Eigen::Map<const FaceMatrix>(faces.data(), faces.size() / 3, 3);
  const int num_v = out.mesh.num_vertices();
  if (out.mesh.num_faces() == 0) throw InvalidInputException(file.path() + ": /mesh/faces is empty");
  for (std::int32_t v : faces)
    if (v < 0 || v >= num_v)
      throw InvalidInputException(file.path() + ": /mesh/faces has vertex index " + std::to_string(v) +
                                  " out of range [0, " + std::to_string(num_v) + ")");
  const std::vector<std::int32_t> samples = file.read<std::int32_t>("/samples/vertex");
  for (std::int32_t v : samples)
    if (v < 0 || v >= num_v)
      throw InvalidInputException(file.path() + ": /samples/vertex has vertex index " + std::to_string(v) +
                                  " out of range");
  out.sample_vertex.assign(samples.begin(), samples.end());
  out.vertex_sample = nearest_sample_of_vertex(HalfedgeMesh(out.mesh), out.sample_vertex);
  return out;
}

std::vector<std::uint8_t> read_slippability(const Hdf5Reader& file, std::size_t num_samples) {
  std::vector<std::uint8_t> classes = file.read<std::uint8_t>("/slippage/slippability");
  if (classes.size() != num_samples)
    throw InvalidInputException(file.path() + ": /slippage/slippability has " + std::to_string(classes.size()) +
                                " values for " + std::to_string(num_samples) + " samples");
  for (std::uint8_t t : classes)
    if (t > 3) throw InvalidInputException(file.path() + ": /slippage/slippability has class " + std::to_string(t));
  return classes;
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

}  // namespace rsym
