// Shaded pictures of a triangle mesh with per-vertex colours, on the CPU (io/raster_image.h):
// the picture part of `rsym render`.
//
// Camera: the eye looks at the centre of the mesh's bounding box from the direction
//   e = cos(elevation) (cos(azimuth) a + sin(azimuth) b) + sin(elevation) u,
// u the up axis (x, y or z) and (a, b, u) a right-handed frame: up z -> a = x, b = y;
// up y -> a = z, b = x; up x -> a = y, b = z. So with up z, azimuth 0 / elevation 0 looks from
// +x, azimuth 90 from +y, elevation 90 from straight above. The up axis points up in the
// picture (screen right = u x e). Orthographic by default; `perspective` puts the eye at
// 2.5 bounding-sphere radii from the centre (a ~23 degree field of view). Either way the
// projected mesh is scaled to fill the picture minus a margin, keeping its aspect ratio.
//
// Shading: Gouraud; each triangle corner's colour times headlight_shade(n . e) (a light at
// the eye, both sides lit), n the area-weighted normal of the corner's vertex over the incident
// faces within crease_angle of this face (so a cube's faces stay flat up to its edges while a
// smooth surface shades smoothly). Anti-aliasing: rendered at
// `supersampling` times the size and box-filtered down.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "io/raster_image.h"
#include "kernels/triangle_mesh.h"

namespace rsym {

struct MeshViewOptions {
  int width = 800;                 // picture size in pixels
  int height = 800;
  double azimuth_degrees = 35;     // see above; the default is a three-quarter view
  double elevation_degrees = 25;
  int up_axis = 2;                 // 0 = x, 1 = y, 2 = z (TOSCA and most scans are z-up)
  bool perspective = false;        // false: orthographic
  double margin_fraction = 0.04;   // empty border on each side, fraction of the picture size
  int supersampling = 2;           // rendering scale before the box filter (1 = none); lowered
                                   // so the rendered canvas stays within 4096 x 4096 pixels
                                   // (memory: 7 bytes per canvas pixel)
  double ambient = 0.25;           // shade of a surface seen edge-on (1 = no shading)
  double crease_angle_degrees = 40;  // faces meeting at a larger angle shade separately
  Rgb background = {255, 255, 255};
};

// How 3D points map into the picture (after supersampling is undone: final pixels).
struct MeshProjection {
  Eigen::Matrix3d rotation;        // rows: screen right, screen up, toward the eye
  Eigen::Vector3d centre;          // bounding-box centre
  bool perspective = false;
  double eye_distance = 0;         // from the centre, mesh units (perspective only)
  double scale = 1, offset_x = 0, offset_y = 0;  // pixel = scale * projected + offset

  // (x, y) in pixels of the final picture and depth (distance along the view axis from the
  // eye plane, mesh units; smaller is nearer).
  Eigen::Vector3d project(const Eigen::Vector3d& point) const;
};

struct MeshRendering {
  RasterImage image;               // width x height
  MeshProjection projection;
  DepthBuffer depth;               // at supersampled resolution
  int supersampling = 1;
  double bounding_radius = 0;      // half the bounding-box diagonal, mesh units

  // Whether `point` (on the surface) is the nearest surface at its pixel: its depth is within
  // `tolerance` (fraction of bounding_radius) of the depth buffer there. Off-picture: false.
  bool is_visible(const Eigen::Vector3d& point, double tolerance = 0.02) const;
};

// mesh: V x 3 / F x 3 (at least one face); vertex_colours: V colours. Throws
// InvalidInputException for a size mismatch, an empty mesh or a bad up axis.
MeshRendering render_mesh(const TriangleMesh& mesh, const std::vector<Rgb>& vertex_colours,
                          const MeshViewOptions& options);

}  // namespace rsym
