#include "kernels/primitive_shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "kernels/angles.h"
#include "kernels/portable_random.h"
#include "kernels/triangle_soup.h"

namespace rsym {
namespace {

using Vec3 = Eigen::Vector3d;
using Tri = SoupTriangle;

// Projects p onto a surface in place and returns the unit normal there.
using Projector = std::function<Vec3(Vec3& p)>;

// Area-weighted tangential relaxation: every free vertex moves (by `step`) toward the
// area-weighted mean of its incident face centroids, restricted to the tangent plane, then
// is projected back. Equalises triangle areas and improves angles.
void relax(std::vector<Vec3>& P, const std::vector<Tri>& F, int iterations, double step,
           const Projector& project, const std::vector<char>& locked = {}) {
  const int nv = static_cast<int>(P.size());
  const auto vf = vertex_triangles(nv, F);
  std::vector<Vec3> next(P.size());
  for (int it = 0; it < iterations; ++it) {
    for (int v = 0; v < nv; ++v) {
      next[v] = P[v];
      if (vf[v].empty() || (!locked.empty() && locked[v])) continue;
      Vec3 acc = Vec3::Zero();
      double wsum = 0.0;
      for (int f : vf[v]) {
        const Vec3& a = P[F[f][0]];
        const Vec3& b = P[F[f][1]];
        const Vec3& c = P[F[f][2]];
        const double area = 0.5 * (b - a).cross(c - a).norm();
        acc += area * (a + b + c) / 3.0;
        wsum += area;
      }
      if (wsum <= 0.0) continue;
      Vec3 p = P[v];
      const Vec3 n = project(p);
      Vec3 d = acc / wsum - P[v];
      d -= n * n.dot(d);
      Vec3 q = P[v] + step * d;
      project(q);
      next[v] = q;
    }
    P.swap(next);
  }
}

// ---------------------------------------------------------------------------------------
// Icosphere (unit), class I geodesic subdivision with frequency n: 10 n^2 + 2 vertices.

void unit_icosphere(int n, std::vector<Vec3>& P, std::vector<Tri>& F) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::vector<Vec3> base = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0},
                                  {0, -1, t}, {0, 1, t},  {0, -1, -t}, {0, 1, -t},
                                  {t, 0, -1}, {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  const std::vector<Tri> bf = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                               {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                               {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                               {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  // Exact key: sorted (base vertex, integer weight) pairs with positive weight.
  using Key = std::vector<std::pair<int, int>>;
  std::map<Key, int> index;
  P.clear();
  F.clear();
  auto vertex = [&](const Tri& f, int i, int j) {
    // weights: f[0] -> n - i - j, f[1] -> i, f[2] -> j
    Key key;
    const int w[3] = {n - i - j, i, j};
    for (int k = 0; k < 3; ++k)
      if (w[k] > 0) key.push_back({f[k], w[k]});
    std::sort(key.begin(), key.end());
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    Vec3 p = Vec3::Zero();
    for (const auto& kw : key) p += static_cast<double>(kw.second) * base[kw.first];
    P.push_back(p.normalized());
    const int id = static_cast<int>(P.size()) - 1;
    index.emplace(key, id);
    return id;
  };
  for (const Tri& f : bf) {
    std::vector<std::vector<int>> id(n + 1);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) id[i].push_back(vertex(f, i, j));
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        F.push_back({id[i][j], id[i + 1][j], id[i][j + 1]});
        if (i + j + 1 < n) F.push_back({id[i + 1][j], id[i + 1][j + 1], id[i][j + 1]});
      }
  }
}

int icosphere_frequency(int target_vertices) {
  return std::max(1, static_cast<int>(std::lround(std::sqrt(std::max(0, target_vertices - 2) / 10.0))));
}

// ---------------------------------------------------------------------------------------
// Triangular grids in a 2-D domain (u across, w up). Triangles are CCW in (u, w).

// Bounded patch [0,nx] x rows: even rows nx+1 points at integer u, odd rows nx+2 points
// (u = 0, 0.5, 1.5, ..., nx-0.5, nx). Returns (u index-space coordinate, row) per vertex.
void patch_grid(int nx, int ny, std::vector<Eigen::Vector2d>& uv, std::vector<Tri>& F) {
  uv.clear();
  F.clear();
  std::vector<int> row_start(ny + 2);
  for (int j = 0; j <= ny; ++j) {
    row_start[j] = static_cast<int>(uv.size());
    if (j % 2 == 0) {
      for (int i = 0; i <= nx; ++i) uv.push_back({static_cast<double>(i), j});
    } else {
      uv.push_back({0.0, static_cast<double>(j)});
      for (int i = 0; i < nx; ++i) uv.push_back({i + 0.5, static_cast<double>(j)});
      uv.push_back({static_cast<double>(nx), static_cast<double>(j)});
    }
  }
  for (int j = 0; j < ny; ++j) {
    const int a0 = row_start[j];
    const int b0 = row_start[j + 1];
    auto a = [&](int i) { return a0 + i; };
    auto b = [&](int i) { return b0 + i; };
    if (j % 2 == 0) {  // lower even (nx+1), upper odd (nx+2)
      F.push_back({a(0), b(1), b(0)});
      for (int i = 0; i < nx; ++i) F.push_back({a(i), a(i + 1), b(i + 1)});
      for (int i = 0; i + 1 < nx; ++i) F.push_back({a(i + 1), b(i + 2), b(i + 1)});
      F.push_back({a(nx), b(nx + 1), b(nx)});
    } else {  // lower odd, upper even
      F.push_back({a(0), a(1), b(0)});
      for (int k = 1; k <= nx; ++k) F.push_back({a(k), b(k), b(k - 1)});
      for (int k = 1; k < nx; ++k) F.push_back({a(k), a(k + 1), b(k)});
      F.push_back({a(nx), a(nx + 1), b(nx)});
    }
  }
}

// Periodic in u with m points per row; row j is shifted by 0.5 (j odd). `periodic_rows`
// closes rows (requires an even row count). Vertex (j, i) has index j*m + i.
void periodic_grid(int m, int rows, bool periodic_rows, std::vector<Tri>& F) {
  F.clear();
  const int bands = periodic_rows ? rows : rows - 1;
  for (int j = 0; j < bands; ++j) {
    const int jn = (j + 1) % rows;
    auto a = [&](int i) { return j * m + ((i % m) + m) % m; };
    auto b = [&](int i) { return jn * m + ((i % m) + m) % m; };
    for (int i = 0; i < m; ++i) {
      if (j % 2 == 0) {  // upper row shifted +0.5 relative to lower
        F.push_back({a(i), a(i + 1), b(i)});
        F.push_back({a(i + 1), b(i + 1), b(i)});
      } else {  // upper row shifted -0.5
        F.push_back({a(i), b(i + 1), b(i)});
        F.push_back({a(i), a(i + 1), b(i + 1)});
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// Wavy sheet arclength table.

struct ArcTable {
  std::vector<double> x, s;  // s(x) sampled finely
  double total = 0.0;
  double x_of_s(double target) const {
    if (target <= 0.0) return x.front();
    if (target >= total) return x.back();
    const auto it = std::lower_bound(s.begin(), s.end(), target);
    const size_t k = static_cast<size_t>(it - s.begin());
    const double t = (target - s[k - 1]) / (s[k] - s[k - 1]);
    return x[k - 1] + t * (x[k] - x[k - 1]);
  }
};

ArcTable make_arc_table(double width, double amplitude, double wavelength) {
  ArcTable tab;
  const int n = 20000;
  const double k = 2.0 * kPi / wavelength;
  auto speed = [&](double x) {
    const double d = amplitude * k * std::cos(k * x);
    return std::sqrt(1.0 + d * d);
  };
  tab.x.resize(n + 1);
  tab.s.resize(n + 1);
  tab.s[0] = 0.0;
  const double h = width / n;
  for (int i = 0; i <= n; ++i) tab.x[i] = i * h;
  for (int i = 1; i <= n; ++i) {  // Simpson per interval
    const double x0 = tab.x[i - 1];
    tab.s[i] = tab.s[i - 1] + h / 6.0 * (speed(x0) + 4.0 * speed(x0 + 0.5 * h) + speed(x0 + h));
  }
  tab.total = tab.s[n];
  return tab;
}

void wavy_common(double width, double height, double amplitude, double wavelength,
                 int target_vertices, bool flat, std::vector<Vec3>& P, std::vector<Tri>& F) {
  const ArcTable tab = make_arc_table(width, amplitude, wavelength);
  const double L = tab.total;
  const double s = std::sqrt(L * height / (0.8660254 * std::max(4, target_vertices)));
  const int nx = std::max(1, static_cast<int>(std::lround(L / s)));
  const int ny = std::max(1, static_cast<int>(std::lround(height / (s * 0.8660254))));
  std::vector<Eigen::Vector2d> uv;
  patch_grid(nx, ny, uv, F);
  const double k = 2.0 * kPi / wavelength;
  P.clear();
  for (const auto& q : uv) {
    const double arc = q[0] * L / nx;
    const double y = q[1] * height / ny;
    if (flat) {
      P.push_back({arc, y, 0.0});
    } else {
      const double x = tab.x_of_s(arc);
      P.push_back({x, y, amplitude * std::sin(k * x)});
    }
  }
}

}  // namespace

TriangleMesh icosphere(double radius, int target_vertices) {
  std::vector<Vec3> P;
  std::vector<Tri> F;
  unit_icosphere(icosphere_frequency(target_vertices), P, F);
  relax(P, F, 10, 0.5, [](Vec3& p) {
    p.normalize();
    return p;
  });
  for (Vec3& p : P) p *= radius;
  return to_triangle_mesh(P, F);
}

TriangleMesh plane_patch(double width, double height, int target_vertices) {
  const double s = std::sqrt(width * height / (0.8660254 * std::max(4, target_vertices)));
  const int nx = std::max(1, static_cast<int>(std::lround(width / s)));
  const int ny = std::max(1, static_cast<int>(std::lround(height / (s * 0.8660254))));
  std::vector<Eigen::Vector2d> uv;
  std::vector<Tri> F;
  patch_grid(nx, ny, uv, F);
  std::vector<Vec3> P;
  for (const auto& q : uv) P.push_back({q[0] * width / nx, q[1] * height / ny, 0.0});
  return to_triangle_mesh(P, F);
}

TriangleMesh cylinder(double radius, double height, int target_vertices) {
  const double circ = 2.0 * kPi * radius;
  const double s = std::sqrt(circ * height / (0.8660254 * std::max(8, target_vertices)));
  const int m = std::max(3, static_cast<int>(std::lround(circ / s)));
  const double du = circ / m;
  const int rows = std::max(2, static_cast<int>(std::lround(height / (du * 0.8660254))) + 1);
  std::vector<Tri> F;
  periodic_grid(m, rows, false, F);
  std::vector<Vec3> P;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < m; ++i) {
      const double u = 2.0 * kPi * (i + 0.5 * (j % 2)) / m;
      P.push_back({radius * std::cos(u), radius * std::sin(u), height * j / (rows - 1)});
    }
  return to_triangle_mesh(P, F);
}

TriangleMesh torus(double R, double a, int target_vertices) {
  if (!(R > a && a > 0)) throw std::invalid_argument("torus: need major_radius > minor_radius > 0");
  // conformal coordinate w(v), tabulated
  const int nt = 20000;
  std::vector<double> vt(nt + 1), wt(nt + 1);
  auto dw = [&](double v) { return a / (R + a * std::cos(v)); };
  wt[0] = 0;
  for (int i = 0; i <= nt; ++i) vt[i] = 2.0 * kPi * i / nt;
  for (int i = 1; i <= nt; ++i) {
    const double v0 = vt[i - 1], h = vt[i] - v0;
    wt[i] = wt[i - 1] + h / 6.0 * (dw(v0) + 4.0 * dw(v0 + 0.5 * h) + dw(v0 + h));
  }
  const double W = wt[nt];  // = 2 pi a / sqrt(R^2 - a^2)
  // V = m * rows, rows = W / (du * sqrt3/2), du = 2 pi / m
  const int m = std::max(3, static_cast<int>(std::lround(
                                std::sqrt(std::max(16, target_vertices) * 2.0 * kPi * 0.8660254 / W))));
  int rows = static_cast<int>(std::lround(W / (2.0 * kPi / m * 0.8660254) / 2.0)) * 2;
  rows = std::max(rows, 4);
  auto v_of_w = [&](double w) {
    const auto it = std::lower_bound(wt.begin(), wt.end(), w);
    const size_t k = std::max<size_t>(1, static_cast<size_t>(it - wt.begin()));
    if (k > static_cast<size_t>(nt)) return vt[nt];
    const double t = (w - wt[k - 1]) / (wt[k] - wt[k - 1]);
    return vt[k - 1] + t * (vt[k] - vt[k - 1]);
  };
  std::vector<Tri> F;
  periodic_grid(m, rows, true, F);
  std::vector<Vec3> P;
  for (int j = 0; j < rows; ++j) {
    const double v = v_of_w(W * j / rows);
    for (int i = 0; i < m; ++i) {
      const double u = 2.0 * kPi * (i + 0.5 * (j % 2)) / m;
      const double rr = R + a * std::cos(v);
      P.push_back({rr * std::cos(u), rr * std::sin(u), a * std::sin(v)});
    }
  }
  return to_triangle_mesh(P, F);
}

TriangleMesh ellipsoid(double a, double b, double c, int target_vertices) {
  std::vector<Vec3> P;
  std::vector<Tri> F;
  const int n = icosphere_frequency(target_vertices);
  unit_icosphere(n, P, F);
  for (Vec3& p : P) p = Vec3(a * p.x(), b * p.y(), c * p.z());
  const Vec3 inv2(1.0 / (a * a), 1.0 / (b * b), 1.0 / (c * c));
  auto project = [inv2](Vec3& p) {
    Vec3 g;
    for (int it = 0; it < 8; ++it) {
      const double f = p.cwiseProduct(p).dot(inv2) - 1.0;
      g = 2.0 * p.cwiseProduct(inv2);
      p -= f * g / g.squaredNorm();
      if (std::abs(f) < 1e-14) break;
    }
    g = 2.0 * p.cwiseProduct(inv2);
    return Vec3(g.normalized());
  };
  // relaxation is diffusive: the iterations needed grow with the square of the resolution
  relax(P, F, std::max(150, n * n / 2), 0.5, project);
  return to_triangle_mesh(P, F);
}

TriangleMesh cube(double edge, int target_vertices) {
  const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(std::max(0, target_vertices - 2) / 6.0))));
  std::map<std::array<int, 3>, int> index;
  std::vector<Vec3> P;
  std::vector<Tri> F;
  auto vid = [&](std::array<int, 3> g) {
    auto it = index.find(g);
    if (it != index.end()) return it->second;
    P.push_back(Vec3(g[0], g[1], g[2]) * (edge / n) - Vec3::Constant(0.5 * edge));
    index.emplace(g, static_cast<int>(P.size()) - 1);
    return static_cast<int>(P.size()) - 1;
  };
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
      auto at = [&](int i, int j) {
        std::array<int, 3> g{};
        g[d] = side * n;
        g[d1] = i;
        g[d2] = j;
        return vid(g);
      };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const int p00 = at(i, j), p10 = at(i + 1, j), p11 = at(i + 1, j + 1), p01 = at(i, j + 1);
          Tri t1, t2;
          if ((i + j) % 2 == 0) {
            t1 = {p00, p10, p11};
            t2 = {p00, p11, p01};
          } else {
            t1 = {p00, p10, p01};
            t2 = {p10, p11, p01};
          }
          if (side == 0) {
            std::swap(t1[1], t1[2]);
            std::swap(t2[1], t2[2]);
          }
          F.push_back(t1);
          F.push_back(t2);
        }
    }
  return to_triangle_mesh(P, F);
}

double wavy_sheet_arclength(double width, double amplitude, double wavelength) {
  return make_arc_table(width, amplitude, wavelength).total;
}

TriangleMesh wavy_sheet(double width, double height, double amplitude, double wavelength,
                        int target_vertices) {
  std::vector<Vec3> P;
  std::vector<Tri> F;
  wavy_common(width, height, amplitude, wavelength, target_vertices, false, P, F);
  return to_triangle_mesh(P, F);
}

TriangleMesh wavy_sheet_flat_domain(double width, double height, double amplitude,
                                    double wavelength, int target_vertices) {
  std::vector<Vec3> P;
  std::vector<Tri> F;
  wavy_common(width, height, amplitude, wavelength, target_vertices, true, P, F);
  return to_triangle_mesh(P, F);
}

TriangleMesh bumpy_sphere(double radius, int bump_count, double bump_height, std::uint64_t seed,
                          int target_vertices, double bump_width) {
  std::mt19937_64 rng(seed);
  std::vector<Vec3> centre;
  std::vector<double> height;
  for (int i = 0; i < bump_count; ++i) {
    const double z = 2.0 * uniform01(rng) - 1.0;
    const double phi = 2.0 * kPi * uniform01(rng);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    centre.push_back({r * std::cos(phi), r * std::sin(phi), z});
    height.push_back(bump_height * (0.5 + 0.5 * uniform01(rng)));
  }
  const double sigma = bump_width;
  auto rad = [&](const Vec3& dir) {
    double r = radius;
    for (size_t i = 0; i < centre.size(); ++i) {
      const double ang = std::acos(std::clamp(dir.dot(centre[i]), -1.0, 1.0));
      r += height[i] * std::exp(-ang * ang / (2 * sigma * sigma));
    }
    return r;
  };
  std::vector<Vec3> P;
  std::vector<Tri> F;
  unit_icosphere(icosphere_frequency(target_vertices), P, F);
  auto project = [&](Vec3& p) {
    const Vec3 dir = p.normalized();
    p = dir * rad(dir);
    // normal of r = rad(dir) dir: gradient of |p| - rad(p/|p|) by central differences
    const double h = 1e-6;
    Vec3 g;
    for (int k = 0; k < 3; ++k) {
      Vec3 pp = p, pm = p;
      pp[k] += h;
      pm[k] -= h;
      g[k] = ((pp.norm() - rad(pp.normalized())) - (pm.norm() - rad(pm.normalized()))) / (2 * h);
    }
    return Vec3(g.normalized());
  };
  for (Vec3& p : P) project(p);
  relax(P, F, 30, 0.5, project);
  return to_triangle_mesh(P, F);
}

TriangleMesh dihedral_polyhedron(int coarse_frequency, double radius_spread, std::uint64_t seed,
                                 int target_vertices) {
  if (coarse_frequency < 1) throw std::invalid_argument("dihedral_polyhedron: coarse_frequency must be >= 1");
  if (!(radius_spread >= 0 && radius_spread < 0.5))
    throw std::invalid_argument("dihedral_polyhedron: radius_spread must be in [0, 0.5)");
  constexpr int kOrder = 5;
  // The icosahedron with a vertex on +z and the mirror plane through it and its neighbour
  // (-t, 0, 1) on y = 0: its subgroup fixing the z axis is then exactly the D5 of the doc.
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const Eigen::Quaterniond to_z = Eigen::Quaterniond::FromTwoVectors(Vec3(-1, t, 0).normalized(), Vec3::UnitZ());
  const Vec3 neighbour = to_z * Vec3(-t, 0, 1).normalized();
  const Eigen::Matrix3d frame =
      (Eigen::AngleAxisd(-std::atan2(neighbour.y(), neighbour.x()), Vec3::UnitZ()) * to_z).toRotationMatrix();

  std::vector<Vec3> coarse;
  std::vector<Tri> coarse_faces;
  unit_icosphere(coarse_frequency, coarse, coarse_faces);
  for (Vec3& p : coarse) p = frame * p;
  // The group's elements, then each coarse vertex's orbit (its least-index image).
  std::vector<Eigen::Matrix3d> group;
  for (int j = 0; j < kOrder; ++j) {
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(2 * kPi * j / kOrder, Vec3::UnitZ()).toRotationMatrix();
    group.push_back(turn);
    group.push_back(turn * Eigen::Vector3d(1, -1, 1).asDiagonal());
  }
  const int nc = static_cast<int>(coarse.size());
  auto nearest_coarse = [&](const Vec3& q) {
    int nearest = 0;
    for (int k = 1; k < nc; ++k)
      if ((coarse[k] - q).squaredNorm() < (coarse[nearest] - q).squaredNorm()) nearest = k;
    return nearest;
  };
  // Orbits: each vertex's least-index image is its orbit's representative, and each member
  // records one element that carries the representative onto it.
  std::vector<int> orbit(static_cast<std::size_t>(nc), -1), carrier(static_cast<std::size_t>(nc), -1);
  std::vector<int> orbit_size(static_cast<std::size_t>(nc), 0);
  for (int i = 0; i < nc; ++i) {
    if (orbit[i] >= 0) continue;
    for (int e = 0; e < static_cast<int>(group.size()); ++e) {
      const int j = nearest_coarse(group[e] * coarse[i]);
      if (orbit[j] < 0) {
        orbit[j] = i;
        carrier[j] = e;
        ++orbit_size[i];
      }
    }
  }
  // Each orbit gets its own radius and, where no mirror or the axis holds its points (orbits
  // of 10), its own small turn off the icosphere: the cone points then lie at irregular
  // distances with irregular deficits, so no other element of the icosahedron's group nearly
  // survives.
  std::mt19937_64 rng(seed);
  const double edge = (coarse[coarse_faces[0][0]] - coarse[coarse_faces[0][1]]).norm();
  std::vector<Vec3> corner(static_cast<std::size_t>(nc));
  for (int i = 0; i < nc; ++i) {
    if (orbit[i] != i) continue;
    const double radius = 1.0 + radius_spread * (2.0 * uniform01(rng) - 1.0);
    Vec3 direction = coarse[i];
    if (orbit_size[i] == static_cast<int>(group.size())) {
      Vec3 e1 = direction.unitOrthogonal(), e2 = direction.cross(e1);
      const double angle = 2 * kPi * uniform01(rng), shift = 0.3 * edge * uniform01(rng);
      direction = (direction + shift * (std::cos(angle) * e1 + std::sin(angle) * e2)).normalized();
    }
    corner[i] = radius * direction;
  }
  for (int i = 0; i < nc; ++i)
    if (orbit[i] != i) corner[i] = group[carrier[i]] * corner[orbit[i]];

  // A finer icosphere (frequency a multiple of the coarse one, so its vertices include the
  // coarse ones and its edges nest in the coarse edges' planes), each vertex carried onto the
  // flat face of its coarse triangle by its barycentric coordinates there: every small
  // triangle lies in one face, and a vertex on a coarse edge lands on that edge.
  const int multiple = std::max(1, static_cast<int>(std::lround(
                                       static_cast<double>(icosphere_frequency(target_vertices)) / coarse_frequency)));
  std::vector<Vec3> P;
  std::vector<Tri> F;
  unit_icosphere(coarse_frequency * multiple, P, F);
  for (Vec3& p : P) {
    const Vec3 d = frame * p;
    bool placed = false;
    for (const Tri& f : coarse_faces) {
      const Vec3 &q0 = coarse[f[0]], &q1 = coarse[f[1]], &q2 = coarse[f[2]];
      // Signed by the face's orientation, so that the opposite cone does not count.
      const double sign = q0.dot(q1.cross(q2)) > 0 ? 1.0 : -1.0;
      const double a = sign * q1.cross(q2).dot(d), b = sign * q2.cross(q0).dot(d), c = sign * q0.cross(q1).dot(d);
      constexpr double kTolerance = 1e-9;
      if (!(a >= -kTolerance && b >= -kTolerance && c >= -kTolerance)) continue;
      // d = (a q0 + b q1 + c q2) / det up to scale: a, b, c are its barycentric weights.
      const double sum = a + b + c;
      p = (a * corner[f[0]] + b * corner[f[1]] + c * corner[f[2]]) / sum;
      placed = true;
      break;
    }
    if (!placed) throw std::logic_error("dihedral_polyhedron: a direction in no face");
  }
  return to_triangle_mesh(P, F);
}

}  // namespace rsym
