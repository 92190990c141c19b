#include "io/mesh_reader_common.h"

#include <cstdio>

#include "kernels/errors.h"
#include "kernels/polygon_triangulation.h"

namespace rsym::mesh_reading {
namespace {

std::string on_one_line(std::string text) {
  for (char& c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) c = ' ';
  }
  return text;
}

}  // namespace

std::string quote_token(std::string_view token) {
  constexpr size_t kMaxShown = 24;
  std::string shown = "'";
  for (size_t i = 0; i < token.size() && i < kMaxShown; ++i) {
    const auto byte = static_cast<unsigned char>(token[i]);
    shown += (byte >= 0x20 && byte < 0x7f) ? static_cast<char>(byte) : '?';
  }
  if (token.size() > kMaxShown) shown += "...";
  shown += "'";
  return shown;
}

std::string coordinate_problem(const double xyz[3]) {
  for (int axis = 0; axis < 3; ++axis) {
    if (std::isnan(xyz[axis])) return "a NaN coordinate";
    if (std::isinf(xyz[axis])) return "an infinite coordinate";
    if (std::abs(xyz[axis]) > kMaxCoordinateMagnitude) {
      char magnitude[32];
      std::snprintf(magnitude, sizeof(magnitude), "%g", std::abs(xyz[axis]));
      return std::string("a coordinate of magnitude ") + magnitude +
             ", beyond what rsym can compute with (|x| <= " + kMaxCoordinateMagnitudeText + ")";
    }
  }
  return "no unusable coordinate";
}

void ErrorReporter::fail(const std::string& problem) const {
  throw InvalidInputException(on_one_line(path_ + ": " + problem));
}

MeshReadResult MeshBuilder::finish(const char* format) const {
  MeshReadResult result;
  result.format = format;
  result.polygons_triangulated = polygons_triangulated_;
  result.mesh.vertices.resize(vertex_count(), 3);
  std::copy(coordinates_.begin(), coordinates_.end(), result.mesh.vertices.data());

  std::vector<int> triangles;
  triangles.reserve(corners_.size() + 3 * static_cast<size_t>(polygons_triangulated_));
  PolygonTriangulator triangulator;
  size_t offset = 0;
  for (const int corner_count : corner_counts_) {
    const int* corners = corners_.data() + offset;
    if (corner_count == 3) {
      triangles.insert(triangles.end(), corners, corners + 3);
    } else {
      triangulator.triangulate(result.mesh.vertices, corners, corner_count, triangles);
    }
    offset += corner_count;
  }
  result.mesh.faces.resize(static_cast<Eigen::Index>(triangles.size() / 3), 3);
  std::copy(triangles.begin(), triangles.end(), result.mesh.faces.data());
  return result;
}

void require_vertices_and_faces(const MeshBuilder& builder, const ErrorReporter& errors) {
  if (builder.vertex_count() == 0) errors.fail("the file has no vertices");
  if (builder.face_count() == 0) {
    errors.fail("the file has " + str(builder.vertex_count()) + " vertices but no faces");
  }
}

}  // namespace rsym::mesh_reading
