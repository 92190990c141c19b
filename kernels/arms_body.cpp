#include "kernels/arms_body.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include <Eigen/Geometry>

#include "kernels/angles.h"
#include "kernels/implicit_surface.h"
#include "kernels/isotropic_remeshing.h"
#include "kernels/marching_tetrahedra.h"
#include "kernels/portable_random.h"
#include "kernels/triangle_soup.h"

namespace rsym {
namespace {

using Vec3 = Eigen::Vector3d;
using Tri = SoupTriangle;

// The arms body's field (negative inside): the body ellipsoid, smooth-unioned with each arm.
struct ArmsField : ImplicitSurface {
  std::vector<ArmShape> arms;  // one per arm
  double body_r = 1.0, body_rz = 0.6, body_rz_below = 0.6;
  double body_ripple = 0.0;  // equatorial radius x (1 + ripple cos(lobes (phi - pi / lobes)))
  int body_lobes = 5;
  double egg = 0.35;
  double s_mid = 2.2, rho = 0.7;
  double blend = 0.15;

  double theta(int i) const { return arms[i].bend; }
  double s1(int i) const { return s_mid - 0.5 * rho * std::abs(theta(i)); }
  int arm_count() const { return static_cast<int>(arms.size()); }
  double axis_length(int i) const { return arms[i].length + arms[i].cap; }

  // Per-arm constants (filled by prepare()).
  struct ArmConst {
    Vec3 ex, ey, ez;  // axis, sideways, up (ez = (0, 0, 1) for an arm in the equatorial plane)
    double t = 0, sg = 1, c = 1, sn = 0, s1 = 0;
    bool bent = false;
  };
  std::vector<ArmConst> ac;
  void prepare() {
    ac.resize(arms.size());
    for (int i = 0; i < arm_count(); ++i) {
      ArmConst& a = ac[i];
      const double ang = arms[i].azimuth;
      const double up = arms[i].elevation;
      a.ex = {std::cos(ang) * std::cos(up), std::sin(ang) * std::cos(up), std::sin(up)};
      a.ey = {-std::sin(ang), std::cos(ang), 0.0};
      a.ez = {-std::cos(ang) * std::sin(up), -std::sin(ang) * std::sin(up), std::cos(up)};  // ex x ey
      const double th = theta(i);
      a.bent = std::abs(th) >= 1e-12;
      a.sg = th > 0 ? 1.0 : -1.0;
      a.t = std::abs(th);
      a.c = std::cos(a.t);
      a.sn = std::sin(a.t);
      a.s1 = s1(i);
    }
    build_boxes();
  }

  // Straight-arm coordinates (s along the axis, y sideways, z up) of a point q given in the
  // arm frame. Proximal part: q itself; arc of radius rho about the centre (s1, rho) in the
  // (x, z) plane (mirrored for downward bends): polar coordinates; distal part: rotated
  // back by the bend angle.
  void to_straight(int i, const Vec3& q, double& s, double& y, double& z) const {
    const ArmConst& a = ac[i];
    y = q.y();
    if (!a.bent) {
      s = q.x();
      z = q.z();
      return;
    }
    const double zq = a.sg * q.z();
    const double dx = q.x() - a.s1, dz = zq - rho;
    double zl;
    // polar angle phi = atan2(dx, -dz): proximal for phi <= 0, arc for 0 < phi < t
    if (dx < 0.0 || (dx == 0.0 && dz <= 0.0)) {
      s = q.x();
      zl = zq;
    } else {
      const double ddx = dx * a.c + dz * a.sn;  // sign of sin(phi - t)
      if (ddx < 0.0) {
        s = a.s1 + rho * std::atan2(dx, -dz);
        zl = rho - std::sqrt(dx * dx + dz * dz);
      } else {
        const double ddz = dz * a.c - dx * a.sn;
        s = a.s1 + rho * a.t + ddx;
        zl = rho + ddz;
      }
    }
    z = a.sg * zl;
  }

  // Inverse: arm-frame point of straight coordinates (only used for s beyond the arc).
  Vec3 from_straight(int i, double s, double y, double z) const {
    const double th = theta(i);
    if (std::abs(th) < 1e-12) return {s, y, z};
    const double sg = th > 0 ? 1.0 : -1.0;
    const double t = std::abs(th);
    const double a1 = s1(i);
    const double zl = sg * z;
    double qx, qz;
    if (s <= a1) {
      qx = s;
      qz = zl;
    } else if (s < a1 + rho * t) {
      const double phi = (s - a1) / rho, r = rho - zl;
      qx = a1 + r * std::sin(phi);
      qz = rho - r * std::cos(phi);
    } else {
      const double ddx = s - a1 - rho * t, ddz = zl - rho;
      const double c = std::cos(t), sn = std::sin(t);
      qx = a1 + ddx * c - ddz * sn;
      qz = rho + ddx * sn + ddz * c;
    }
    return {qx, y, sg * qz};
  }

  Vec3 world(int i, const Vec3& q) const { return q.x() * ac[i].ex + q.y() * ac[i].ey + q.z() * ac[i].ez; }

  double arm(int i, const Vec3& p) const {
    const Vec3 q(p.dot(ac[i].ex), p.dot(ac[i].ey), p.dot(ac[i].ez));
    double s, y, z;
    to_straight(i, q, s, y, z);
    const ArmShape& shape = arms[i];
    const double bead = shape.bead_amplitude == 0.0
                            ? 1.0
                            : 1.0 + shape.bead_amplitude *
                                        std::sin(2.0 * kPi * std::clamp(s - body_r, 0.0, std::max(shape.length - body_r, 0.0)) /
                                                 shape.bead_wavelength);
    const double ry = shape.half_width * bead, rz = shape.half_height * bead, rt = shape.cap;
    const double w = std::max(1.0 + egg * z / rz, 0.3);
    const double cap = std::max(s - shape.length, 0.0) / rt;
    const double back = std::max(-s, 0.0) / rt;
    const double yy = y / (ry * w), zz = z / rz;
    return (std::sqrt(yy * yy + zz * zz + cap * cap + back * back) - 1.0) * std::min(ry, rz);
  }

  static double smin(double a, double b, double kk) {
    const double h = std::clamp(0.5 + 0.5 * (b - a) / kk, 0.0, 1.0);
    return b + (a - b) * h - kk * h * (1.0 - h);
  }

  // Per-arm axis-aligned boxes (axis samples grown by 1.0 > max radius + blend reach); far
  // outside its box an arm's field exceeds 0.29 > blend, so it cannot change the zero set
  // and a constant stands in for it.
  std::vector<Vec3> box_lo, box_hi;
  void build_boxes() {
    box_lo.assign(arms.size(), Vec3::Constant(1e300));
    box_hi.assign(arms.size(), Vec3::Constant(-1e300));
    for (int i = 0; i < arm_count(); ++i) {
      for (int q = 0; q <= 200; ++q) {
        const Vec3 p = world(i, from_straight(i, axis_length(i) * q / 200.0, 0, 0));
        box_lo[i] = box_lo[i].cwiseMin(p);
        box_hi[i] = box_hi[i].cwiseMax(p);
      }
      box_lo[i] -= Vec3::Constant(1.0);
      box_hi[i] += Vec3::Constant(1.0);
    }
  }
  bool in_box(int i, const Vec3& p) const {
    if (box_lo.empty()) return true;
    return (p.array() >= box_lo[i].array()).all() && (p.array() <= box_hi[i].array()).all();
  }

  double value(const Vec3& p) const override {
    double radius = body_r;
    if (body_ripple != 0.0 && (p.x() != 0.0 || p.y() != 0.0))
      radius *= 1.0 + body_ripple * std::cos(body_lobes * (std::atan2(p.y(), p.x()) - kPi / body_lobes));
    const double bx = p.x() / radius, by = p.y() / radius, bz = p.z() / (p.z() >= 0 ? body_rz : body_rz_below);
    // One scale for both halves keeps the field continuous at z = 0 (the zero set is exact).
    double d = (std::sqrt(bx * bx + by * by + bz * bz) - 1.0) * body_rz;
    for (int i = 0; i < arm_count(); ++i) d = smin(d, in_box(i, p) ? arm(i, p) : 1.0, blend);
    return d;
  }

  Vec3 tip(int i) const { return world(i, from_straight(i, axis_length(i), 0.0, 0.0)); }
};

std::vector<ArmShape> identical_arms(int arm_count, const std::vector<double>& bend_angles) {
  if (arm_count < 1 || arm_count > 12) throw std::invalid_argument("arms_body: arm_count must be in [1,12]");
  std::vector<ArmShape> arms(static_cast<size_t>(arm_count));
  for (int i = 0; i < arm_count; ++i) {
    arms[i].azimuth = 2.0 * kPi * i / arm_count;
    if (i < static_cast<int>(bend_angles.size())) arms[i].bend = bend_angles[i];
  }
  return arms;
}

}  // namespace

ArmsBody arms_body(int arm_count, std::uint64_t seed, int target_vertices,
                   const std::vector<double>& bend_angles) {
  ArmsBodyDesign design;
  design.arms = identical_arms(arm_count, bend_angles);
  return arms_body(design, seed, target_vertices);
}

ArmsBody arms_body(const ArmsBodyDesign& design, std::uint64_t seed, int target_vertices) {
  const std::vector<ArmShape>& arms = design.arms;
  if (arms.empty() || arms.size() > 12) throw std::invalid_argument("arms_body: 1 to 12 arms");
  ArmsField field;
  field.arms = arms;
  field.body_r = design.body_radius;
  field.body_rz = design.body_half_height;
  field.body_rz_below = design.body_half_height_below;
  field.body_ripple = design.body_ripple;
  field.body_lobes = design.body_lobes;
  for (const ArmShape& a : arms) {
    if (std::abs(a.bend) > 0.5 * kPi) throw std::invalid_argument("arms_body: |bend angle| must be <= pi/2");
    if (std::abs(a.elevation) > 0.25 * kPi) throw std::invalid_argument("arms_body: |elevation| must be <= pi/4");
    if (!(a.half_width > 0 && a.half_height > 0 && a.cap > 0 && a.length > 0))
      throw std::invalid_argument("arms_body: arm sizes must be positive");
    if (!(std::abs(a.bead_amplitude) < 0.5) || !(a.bead_wavelength > 0))
      throw std::invalid_argument("arms_body: |bead_amplitude| must be < 0.5 and bead_wavelength > 0");
    if (a.bend != 0 && !(a.length > field.s_mid + 0.5 * field.rho * std::abs(a.bend)))
      throw std::invalid_argument("arms_body: a bent arm must reach beyond its bend");
  }
  if (!(field.body_r > 0 && field.body_rz > 0 && field.body_rz_below > 0))
    throw std::invalid_argument("arms_body: body sizes must be positive");
  if (!(std::abs(field.body_ripple) < 0.5) || field.body_lobes < 1)
    throw std::invalid_argument("arms_body: |body_ripple| must be < 0.5 and body_lobes >= 1");
  field.prepare();
  const int arm_count = field.arm_count();
  // bounding box from the body and sampled arm axes
  const double body_reach = field.body_r * (1.0 + std::abs(field.body_ripple));
  Vec3 lo(-body_reach, -body_reach, -std::max(field.body_rz, field.body_rz_below)), hi = -lo;
  for (int i = 0; i < arm_count; ++i)
    for (int q = 0; q <= 100; ++q) {
      const Vec3 p = field.world(i, field.from_straight(i, field.axis_length(i) * q / 100.0, 0, 0));
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  const double margin = 0.5;
  lo -= Vec3::Constant(margin);
  hi += Vec3::Constant(margin);
  std::mt19937_64 rng(seed);
  // Marching grid: 0.06, or finer where an arm is thin (3 cells across its narrowest part).
  double thinnest = INFINITY;
  for (const ArmShape& a : arms)
    thinnest = std::min({thinnest, 0.65 * a.half_width * (1 - std::abs(a.bead_amplitude)),
                         a.half_height * (1 - std::abs(a.bead_amplitude))});
  const double h = std::min(0.06, thinnest / 3.0);
  Vec3 jitter;
  for (int k = 0; k < 3; ++k) jitter[k] = (uniform01(rng) - 0.5) * h;
  TriangleSoup soup = marching_tetrahedra(field, lo + jitter, hi, h);
  IsotropicRemesher rm(field, std::move(soup.points), std::move(soup.triangles));
  rm.project_all();
  const int target = std::max(200, target_vertices);
  double L = std::sqrt(rm.area() / (0.8660254 * target));
  rm.iterate(L, 4);
  L *= std::sqrt(static_cast<double>(rm.alive_vertices()) / target);
  rm.iterate(L, 4);
  L *= std::sqrt(static_cast<double>(rm.alive_vertices()) / target);
  rm.iterate(L, 4);
  ArmsBody out;
  std::vector<int> tips;
  for (int i = 0; i < arm_count; ++i) {
    const Vec3 t = field.tip(i);
    out.tip_points.push_back(t);
    const int v = rm.nearest_vertex(t);
    rm.lock_at(v, t);
    tips.push_back(v);
  }
  rm.finish(4);
  std::vector<int> remap;
  out.mesh = rm.compact(remap);
  {  // marching tetrahedra orient toward the outside; make sure (volume must be positive)
    std::vector<Vec3> CP(out.mesh.vertices.rows());
    std::vector<Tri> CF(out.mesh.faces.rows());
    for (size_t v = 0; v < CP.size(); ++v) CP[v] = out.mesh.vertices.row(static_cast<Eigen::Index>(v));
    for (size_t f = 0; f < CF.size(); ++f)
      for (int q = 0; q < 3; ++q) CF[f][q] = out.mesh.faces(static_cast<Eigen::Index>(f), q);
    if (signed_volume(CP, CF) < 0) out.mesh.faces.col(1).swap(out.mesh.faces.col(2));
  }
  for (int v : tips) out.tip_vertices.push_back(remap[v]);
  // A bent arm is a rigid copy beyond its arc; a straight one beyond the body's blend.
  double rigid = INFINITY;
  for (int i = 0; i < arm_count; ++i) {
    const double start = field.ac[i].bent ? field.s_mid + 0.5 * field.rho * std::abs(field.theta(i))
                                          : field.body_r + field.blend;
    rigid = std::min(rigid, field.axis_length(i) - start);
  }
  for (const ArmShape& a : arms)
    if (a.half_width != arms[0].half_width || a.half_height != arms[0].half_height || a.cap != arms[0].cap ||
        a.bead_amplitude != arms[0].bead_amplitude || a.bead_wavelength != arms[0].bead_wavelength)
      rigid = 0;  // the arms differ: no part of them is a copy of another
  out.arm_tip_rigid_length = std::max(rigid, 0.0);
  return out;
}

ArmsBody arms_body_dihedral(std::uint64_t seed, int target_vertices) {
  ArmsBodyDesign design;
  design.arms = identical_arms(5, {});
  for (ArmShape& arm : design.arms) arm.bead_amplitude = 0.3;
  design.body_ripple = 0.15;
  design.body_lobes = 5;
  return arms_body(design, seed, target_vertices);
}

ArmsBody tripod(TripodArms kind, std::uint64_t seed, int target_vertices) {
  struct Arm {
    double half_height, cap, length;
  };
  static const Arm identical[] = {{0.10, 0.14, 1.2}, {0.10, 0.14, 1.2}, {0.10, 0.14, 1.2}};
  static const Arm distinct[] = {{0.06, 0.08, 1.1}, {0.10, 0.14, 1.3}, {0.17, 0.20, 1.2}};
  static const double azimuth_degrees[] = {0, 110, 235}, elevation_degrees[] = {25, -15, 35};
  const Arm* arms = kind == TripodArms::identical ? identical : distinct;
  ArmsBodyDesign design;
  design.body_radius = 0.1;
  design.body_half_height = 0.08;
  design.body_half_height_below = 0.06;
  for (int i = 0; i < 3; ++i) {
    ArmShape shape;
    shape.azimuth = azimuth_degrees[i] * kPi / 180.0;
    shape.elevation = elevation_degrees[i] * kPi / 180.0;
    shape.half_height = arms[i].half_height;
    shape.half_width = arms[i].half_height * (0.28 / 0.22);  // the 5-arm body's proportions
    shape.cap = arms[i].cap;
    shape.length = arms[i].length;
    design.arms.push_back(shape);
  }
  return arms_body(design, seed, target_vertices);
}

}  // namespace rsym
