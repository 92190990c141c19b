#include "io/mesh_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "kernels/errors.h"

namespace rsym {
namespace {

constexpr double kPerspectiveEyeDistance = 2.5;  // in bounding-sphere radii

Eigen::Matrix3d view_rotation(const MeshViewOptions& options) {
  if (options.up_axis < 0 || options.up_axis > 2)
    throw InvalidInputException("up axis " + std::to_string(options.up_axis) + " is not 0, 1 or 2");
  const int u = options.up_axis, a = (u + 1) % 3, b = (u + 2) % 3;  // (a, b, u) right-handed
  Eigen::Vector3d up = Eigen::Vector3d::Zero(), axis_a = up, axis_b = up;
  up[u] = 1;
  axis_a[a] = 1;
  axis_b[b] = 1;
  const double azimuth = options.azimuth_degrees * M_PI / 180, elevation = options.elevation_degrees * M_PI / 180;
  const Eigen::Vector3d eye = std::cos(elevation) * (std::cos(azimuth) * axis_a + std::sin(azimuth) * axis_b) +
                              std::sin(elevation) * up;
  Eigen::Vector3d right = up.cross(eye);
  // Looking straight along the up axis: any horizontal direction will do; take b.
  right = right.norm() > 1e-9 ? right.normalized() : axis_b;
  const Eigen::Vector3d screen_up = eye.cross(right).normalized();
  Eigen::Matrix3d rotation;
  rotation.row(0) = right;
  rotation.row(1) = screen_up;
  rotation.row(2) = eye;
  return rotation;
}

// Camera-space coordinates before fitting: (x, y) on the picture plane (y up), depth from the
// eye plane.
Eigen::Vector3d camera_point(const MeshProjection& p, const Eigen::Vector3d& point) {
  const Eigen::Vector3d q = p.rotation * (point - p.centre);
  const double depth = p.eye_distance - q.z();
  if (!p.perspective) return {q.x(), q.y(), depth};
  // Points behind the eye cannot occur: the eye is outside the bounding sphere.
  const double focal = p.eye_distance;  // keeps the centre's scale at 1
  return {focal * q.x() / depth, focal * q.y() / depth, depth};
}

}  // namespace

Eigen::Vector3d MeshProjection::project(const Eigen::Vector3d& point) const {
  const Eigen::Vector3d c = camera_point(*this, point);
  return {scale * c.x() + offset_x, -scale * c.y() + offset_y, c.z()};
}

bool MeshRendering::is_visible(const Eigen::Vector3d& point, double tolerance) const {
  const Eigen::Vector3d p = projection.project(point);
  const int x = static_cast<int>(std::floor(p.x() * supersampling));
  const int y = static_cast<int>(std::floor(p.y() * supersampling));
  if (x < 0 || y < 0 || x >= depth.width() || y >= depth.height()) return false;
  // The nearest depth in a small neighbourhood: the point may sit on a silhouette pixel.
  float nearest = std::numeric_limits<float>::infinity();
  for (int dy = -supersampling; dy <= supersampling; ++dy)
    for (int dx = -supersampling; dx <= supersampling; ++dx) {
      const int sx = x + dx, sy = y + dy;
      if (sx >= 0 && sy >= 0 && sx < depth.width() && sy < depth.height())
        nearest = std::min(nearest, depth.depth(sx, sy));
    }
  return p.z() <= nearest + tolerance * bounding_radius;
}

MeshRendering render_mesh(const TriangleMesh& mesh, const std::vector<Rgb>& vertex_colours,
                          const MeshViewOptions& options) {
  if (mesh.num_faces() == 0 || mesh.num_vertices() == 0) throw InvalidInputException("mesh has no faces");
  if (static_cast<int>(vertex_colours.size()) != mesh.num_vertices())
    throw InvalidInputException("vertex colours: " + std::to_string(vertex_colours.size()) + " for " +
                                std::to_string(mesh.num_vertices()) + " vertices");
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces(f, k) < 0 || mesh.faces(f, k) >= mesh.num_vertices())
        throw InvalidInputException("face " + std::to_string(f) + " has vertex index " +
                                    std::to_string(mesh.faces(f, k)) + " out of range");
  int ss = std::max(1, options.supersampling);
  constexpr double kMaxCanvasPixels = 4096.0 * 4096.0;
  while (ss > 1 && double(options.width) * ss * double(options.height) * ss > kMaxCanvasPixels) --ss;

  MeshRendering out;
  out.supersampling = ss;
  MeshProjection& projection = out.projection;
  projection.rotation = view_rotation(options);
  const Eigen::Vector3d lo = mesh.vertices.colwise().minCoeff().transpose();
  const Eigen::Vector3d hi = mesh.vertices.colwise().maxCoeff().transpose();
  projection.centre = (lo + hi) / 2;
  out.bounding_radius = std::max((hi - lo).norm() / 2, 1e-12);
  projection.perspective = options.perspective;
  projection.eye_distance = kPerspectiveEyeDistance * out.bounding_radius;

  // Fit: the projected vertices' extent, centred, into the picture minus the margin.
  Eigen::MatrixXd camera(mesh.num_vertices(), 3);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    camera.row(v) = camera_point(projection, mesh.vertices.row(v).transpose()).transpose();
  const double min_x = camera.col(0).minCoeff(), max_x = camera.col(0).maxCoeff();
  const double min_y = camera.col(1).minCoeff(), max_y = camera.col(1).maxCoeff();
  const double margin = options.margin_fraction * std::min(options.width, options.height);
  const double usable_w = std::max(1.0, options.width - 2 * margin), usable_h = std::max(1.0, options.height - 2 * margin);
  const double extent_x = std::max(max_x - min_x, 1e-12), extent_y = std::max(max_y - min_y, 1e-12);
  projection.scale = std::min(usable_w / extent_x, usable_h / extent_y);
  projection.offset_x = options.width / 2.0 - projection.scale * (min_x + max_x) / 2;
  projection.offset_y = options.height / 2.0 + projection.scale * (min_y + max_y) / 2;

  // Face normals (length = twice the area) and the faces around each vertex (CSR).
  const int num_v = mesh.num_vertices(), num_f = mesh.num_faces();
  Eigen::MatrixXd face_normal(num_f, 3);
  std::vector<int> first(num_v + 1, 0), incident(3 * static_cast<std::size_t>(num_f));
  for (int f = 0; f < num_f; ++f) {
    const Eigen::Vector3d p0 = mesh.vertices.row(mesh.faces(f, 0)), p1 = mesh.vertices.row(mesh.faces(f, 1)),
                          p2 = mesh.vertices.row(mesh.faces(f, 2));
    face_normal.row(f) = (p1 - p0).cross(p2 - p0).transpose();
    for (int k = 0; k < 3; ++k) ++first[mesh.faces(f, k) + 1];
  }
  for (int v = 0; v < num_v; ++v) first[v + 1] += first[v];
  {
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (int f = 0; f < num_f; ++f)
      for (int k = 0; k < 3; ++k) incident[fill[mesh.faces(f, k)]++] = f;
  }
  const double crease_cos = std::cos(options.crease_angle_degrees * M_PI / 180);

  RasterImage canvas(options.width * ss, options.height * ss, options.background);
  out.depth = DepthBuffer(canvas.width(), canvas.height());
  std::vector<Eigen::Vector3d> screen(num_v);
  for (int v = 0; v < num_v; ++v) screen[v] = projection.project(mesh.vertices.row(v).transpose());
  const Eigen::Vector3d view_axis = projection.rotation.row(2).transpose();
  const Eigen::Vector3d eye = projection.centre + projection.eye_distance * view_axis;
  for (int f = 0; f < num_f; ++f) {
    const Eigen::Vector3d own = face_normal.row(f).transpose().normalized();
    RasterVertex corners[3];
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.faces(f, k);
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      for (int i = first[v]; i < first[v + 1]; ++i) {
        const Eigen::Vector3d other = face_normal.row(incident[i]).transpose();
        if (other.normalized().dot(own) >= crease_cos) n += other;
      }
      if (!(n.norm() > 0)) n = own;  // degenerate face: shade as facing the eye
      const Eigen::Vector3d position = mesh.vertices.row(v).transpose();
      // Direction from the vertex to the eye: the view axis (orthographic) or toward the eye.
      const Eigen::Vector3d to_eye = options.perspective ? (eye - position).normalized() : view_axis;
      const double cosine = n.norm() > 0 ? n.normalized().dot(to_eye) : 1.0;
      const double shade = headlight_shade(std::isfinite(cosine) ? cosine : 1.0, options.ambient);
      const Rgb c = vertex_colours[v];
      corners[k] = {screen[v].x() * ss, screen[v].y() * ss, screen[v].z(), shade * c.r, shade * c.g, shade * c.b};
    }
    draw_triangle(canvas, out.depth, corners[0], corners[1], corners[2]);
  }
  out.image = downsampled(canvas, ss);
  return out;
}

}  // namespace rsym
