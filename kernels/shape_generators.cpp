#include "kernels/shape_generators.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>
#include <utility>

#include <Eigen/Geometry>

namespace rsym {
namespace {

using Vec3 = Eigen::Vector3d;
using Tri = std::array<int, 3>;
constexpr double kPi = 3.14159265358979323846;

// Uniform double in [0,1) from the top 53 bits (identical on every standard library).
double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

TriangleMesh to_mesh(const std::vector<Vec3>& P, const std::vector<Tri>& F) {
  TriangleMesh m;
  m.vertices.resize(static_cast<Eigen::Index>(P.size()), 3);
  for (size_t i = 0; i < P.size(); ++i) m.vertices.row(static_cast<Eigen::Index>(i)) = P[i];
  m.faces.resize(static_cast<Eigen::Index>(F.size()), 3);
  for (size_t f = 0; f < F.size(); ++f)
    for (int k = 0; k < 3; ++k) m.faces(static_cast<Eigen::Index>(f), k) = F[f][k];
  return m;
}

std::vector<std::vector<int>> vertex_faces(int nv, const std::vector<Tri>& F) {
  std::vector<std::vector<int>> vf(nv);
  for (int f = 0; f < static_cast<int>(F.size()); ++f)
    for (int k = 0; k < 3; ++k) vf[F[f][k]].push_back(f);
  return vf;
}

// Projects p onto a surface in place and returns the unit normal there.
using Projector = std::function<Vec3(Vec3& p)>;

// Area-weighted tangential relaxation: every free vertex moves (by `step`) toward the
// area-weighted mean of its incident face centroids, restricted to the tangent plane, then
// is projected back. Equalises triangle areas and improves angles.
void relax(std::vector<Vec3>& P, const std::vector<Tri>& F, int iterations, double step,
           const Projector& project, const std::vector<char>& locked = {}) {
  const int nv = static_cast<int>(P.size());
  const auto vf = vertex_faces(nv, F);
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

// ---------------------------------------------------------------------------------------
// Arms body: implicit field (negative inside) and isotropic remeshing.

struct ArmsField {
  std::vector<ArmShape> arms;  // one per arm
  double body_r = 1.0, body_rz = 0.6, body_rz_below = 0.6;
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
    const double ry = shape.half_width, rz = shape.half_height, rt = shape.cap;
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

  double value(const Vec3& p) const {
    const double bx = p.x() / body_r, by = p.y() / body_r, bz = p.z() / (p.z() >= 0 ? body_rz : body_rz_below);
    // One scale for both halves keeps the field continuous at z = 0 (the zero set is exact).
    double d = (std::sqrt(bx * bx + by * by + bz * bz) - 1.0) * body_rz;
    for (int i = 0; i < arm_count(); ++i) d = smin(d, in_box(i, p) ? arm(i, p) : 1.0, blend);
    return d;
  }

  Vec3 gradient(const Vec3& p) const {
    const double h = 1e-6;
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
      Vec3 pp = p, pm = p;
      pp[a] += h;
      pm[a] -= h;
      g[a] = (value(pp) - value(pm)) / (2 * h);
    }
    return g;
  }

  // Newton steps along the gradient; returns the unit normal.
  Vec3 project(Vec3& p) const {
    Vec3 g = gradient(p);
    for (int it = 0; it < 20; ++it) {
      const double f = value(p);
      const double g2 = g.squaredNorm();
      if (g2 < 1e-20) break;
      p -= f * g / g2;
      g = gradient(p);
      if (std::abs(f) < 1e-12) break;
    }
    return g.normalized();
  }

  Vec3 tip(int i) const { return world(i, from_straight(i, axis_length(i), 0.0, 0.0)); }
};

// Marching tetrahedra (Kuhn subdivision, 6 tets per cube) of the zero level set.
void marching_tets(const ArmsField& field, const Vec3& lo, const Vec3& hi, double h,
                   const Vec3& jitter, std::vector<Vec3>& P, std::vector<Tri>& F) {
  const Vec3 origin = lo + jitter;
  const int nx = static_cast<int>(std::ceil((hi.x() - origin.x()) / h)) + 1;
  const int ny = static_cast<int>(std::ceil((hi.y() - origin.y()) / h)) + 1;
  const int nz = static_cast<int>(std::ceil((hi.z() - origin.z()) / h)) + 1;
  auto gid = [&](int i, int j, int k) { return (static_cast<long long>(k) * ny + j) * nx + i; };
  auto gpos = [&](int i, int j, int k) { return Vec3(origin.x() + i * h, origin.y() + j * h, origin.z() + k * h); };
  std::vector<double> val(static_cast<size_t>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double v = field.value(gpos(i, j, k));
        if (i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1) v = std::max(v, 1.0);
        val[static_cast<size_t>(gid(i, j, k))] = v;
      }
  std::map<std::pair<long long, long long>, int> edge_vertex;
  P.clear();
  F.clear();
  auto edge_point = [&](long long a, long long b, const Vec3& pa, const Vec3& pb) {
    if (a > b) return -1;  // never called so
    auto key = std::make_pair(a, b);
    auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    const double va = val[static_cast<size_t>(a)], vb = val[static_cast<size_t>(b)];
    double t = va / (va - vb);
    t = std::clamp(t, 0.05, 0.95);
    P.push_back(pa + t * (pb - pa));
    const int id = static_cast<int>(P.size()) - 1;
    edge_vertex.emplace(key, id);
    return id;
  };
  static const int tets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                 {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        long long cid[8];
        Vec3 cp[8];
        bool any_in = false, any_out = false;
        for (int c = 0; c < 8; ++c) {
          const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
          cid[c] = gid(i + di, j + dj, k + dk);
          cp[c] = gpos(i + di, j + dj, k + dk);
          (val[static_cast<size_t>(cid[c])] < 0 ? any_in : any_out) = true;
        }
        if (!any_in || !any_out) continue;
        for (const auto& tet : tets) {
          int in[4], out[4], ni = 0, no = 0;
          for (int c : tet) (val[static_cast<size_t>(cid[c])] < 0 ? in[ni++] : out[no++]) = c;
          if (ni == 0 || no == 0) continue;
          auto ep = [&](int a, int b) {
            return cid[a] < cid[b] ? edge_point(cid[a], cid[b], cp[a], cp[b])
                                   : edge_point(cid[b], cid[a], cp[b], cp[a]);
          };
          auto mid = [&](int a, int b) { return 0.5 * (cp[a] + cp[b]); };
          Vec3 cin = Vec3::Zero(), cout = Vec3::Zero();
          for (int q = 0; q < ni; ++q) cin += cp[in[q]] / ni;
          for (int q = 0; q < no; ++q) cout += cp[out[q]] / no;
          const Vec3 dir = cout - cin;
          // Orientation decided on edge midpoints (never degenerate), normal toward outside.
          auto emit = [&](std::array<std::pair<int, int>, 3> e) {
            const Vec3 m0 = mid(e[0].first, e[0].second), m1 = mid(e[1].first, e[1].second),
                       m2 = mid(e[2].first, e[2].second);
            if ((m1 - m0).cross(m2 - m0).dot(dir) < 0) std::swap(e[1], e[2]);
            F.push_back({ep(e[0].first, e[0].second), ep(e[1].first, e[1].second),
                         ep(e[2].first, e[2].second)});
          };
          if (ni == 1) {
            emit({{{in[0], out[0]}, {in[0], out[1]}, {in[0], out[2]}}});
          } else if (no == 1) {
            emit({{{in[0], out[0]}, {in[1], out[0]}, {in[2], out[0]}}});
          } else {  // quad ac, ad, bd, bc
            const int a = in[0], b = in[1], c = out[0], d = out[1];
            emit({{{a, c}, {a, d}, {b, d}}});
            emit({{{a, c}, {b, d}, {b, c}}});
          }
        }
      }
}

// Small isotropic remesher for a closed manifold mesh lying on an implicit surface.
class Remesher {
 public:
  Remesher(const ArmsField& field, std::vector<Vec3> P, std::vector<Tri> F)
      : field_(field), P_(std::move(P)), F_(std::move(F)) {
    valive_.assign(P_.size(), 1);
    falive_.assign(F_.size(), 1);
    locked_.assign(P_.size(), 0);
    vf_ = vertex_faces(static_cast<int>(P_.size()), F_);
  }

  void project_all() {
    for (size_t v = 0; v < P_.size(); ++v)
      if (valive_[v] && !locked_[v]) field_.project(P_[v]);
  }

  void iterate(double L, int iterations) {
    for (int it = 0; it < iterations; ++it) {
      split_pass(4.0 / 3.0 * L);
      collapse_pass(0.8 * L, 4.0 / 3.0 * L);
      flip_pass(false);
      smooth_pass(3, 0.5);
    }
  }

  void finish(int rounds) {
    for (int r = 0; r < rounds; ++r) {
      flip_pass(true);
      smooth_pass(2, 0.5);
    }
    flip_pass(true);
  }

  int alive_vertices() const { return static_cast<int>(std::count(valive_.begin(), valive_.end(), 1)); }

  double area() const {
    double a = 0;
    for (size_t f = 0; f < F_.size(); ++f)
      if (falive_[f]) a += face_normal_raw(F_[f]).norm() * 0.5;
    return a;
  }

  int nearest_vertex(const Vec3& p) const {
    int best = -1;
    double bd = 1e300;
    for (size_t v = 0; v < P_.size(); ++v)
      if (valive_[v] && (P_[v] - p).squaredNorm() < bd) {
        bd = (P_[v] - p).squaredNorm();
        best = static_cast<int>(v);
      }
    return best;
  }
  void lock_at(int v, const Vec3& p) {
    P_[v] = p;
    locked_[v] = 1;
  }

  // Compact; returns the mesh and maps old vertex ids through `remap`.
  TriangleMesh compact(std::vector<int>& remap) const {
    remap.assign(P_.size(), -1);
    std::vector<Vec3> P;
    std::vector<Tri> F;
    for (size_t v = 0; v < P_.size(); ++v)
      if (valive_[v] && !vf_[v].empty()) {
        remap[v] = static_cast<int>(P.size());
        P.push_back(P_[v]);
      }
    for (size_t f = 0; f < F_.size(); ++f)
      if (falive_[f]) F.push_back({remap[F_[f][0]], remap[F_[f][1]], remap[F_[f][2]]});
    return to_mesh(P, F);
  }

 private:
  const ArmsField& field_;
  std::vector<Vec3> P_;
  std::vector<Tri> F_;
  std::vector<char> valive_, falive_, locked_;
  std::vector<std::vector<int>> vf_;

  Vec3 face_normal_raw(const Tri& t) const { return (P_[t[1]] - P_[t[0]]).cross(P_[t[2]] - P_[t[0]]); }

  // A face is acceptable when non-degenerate and roughly aligned with the surface normal.
  bool face_ok(const Tri& t, const Vec3* override_v = nullptr, int override_id = -1) const {
    auto pos = [&](int v) -> const Vec3& { return v == override_id ? *override_v : P_[v]; };
    const Vec3 a = pos(t[0]), b = pos(t[1]), c = pos(t[2]);
    const Vec3 n = (b - a).cross(c - a);
    const double nn = n.norm();
    const double e2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (nn < 1e-3 * e2) return false;  // sliver
    const Vec3 g = field_.gradient((a + b + c) / 3.0).normalized();
    return n.dot(g) / nn > 0.3;
  }

  void remove_vf(int v, int f) {
    auto& l = vf_[v];
    l.erase(std::remove(l.begin(), l.end(), f), l.end());
  }

  // Faces containing directed edge a->b and b->a; false unless exactly one of each and no
  // other face uses the edge.
  bool edge_faces(int a, int b, int& f1, int& f2) const {
    f1 = f2 = -1;
    int count = 0;
    for (int f : vf_[a]) {
      const Tri& t = F_[f];
      for (int k = 0; k < 3; ++k) {
        if (t[k] == a && t[(k + 1) % 3] == b) f1 = f, ++count;
        if (t[k] == b && t[(k + 1) % 3] == a) f2 = f, ++count;
      }
    }
    return count == 2 && f1 >= 0 && f2 >= 0;
  }
  static int third(const Tri& t, int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (t[k] != a && t[k] != b) return t[k];
    return -1;
  }
  std::vector<int> neighbors(int v) const {
    std::vector<int> n;
    for (int f : vf_[v])
      for (int k = 0; k < 3; ++k)
        if (F_[f][k] != v) n.push_back(F_[f][k]);
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
  }
  std::vector<std::pair<int, int>> edges() const {
    std::vector<std::pair<int, int>> e;
    for (size_t f = 0; f < F_.size(); ++f)
      if (falive_[f])
        for (int k = 0; k < 3; ++k) {
          const int a = F_[f][k], b = F_[f][(k + 1) % 3];
          if (a < b) e.push_back({a, b});
        }
    std::sort(e.begin(), e.end());
    return e;
  }

  void split_pass(double hi) {
    for (const auto& e : edges()) {
      const int a = e.first, b = e.second;
      if ((P_[a] - P_[b]).norm() <= hi) continue;
      int f1, f2;
      if (!edge_faces(a, b, f1, f2)) continue;
      const int c = third(F_[f1], a, b), d = third(F_[f2], a, b);
      Vec3 m = 0.5 * (P_[a] + P_[b]);
      field_.project(m);
      const int mv = static_cast<int>(P_.size());
      P_.push_back(m);
      valive_.push_back(1);
      locked_.push_back(0);
      vf_.emplace_back();
      auto replace = [](Tri t, int from, int to) {
        for (int& x : t)
          if (x == from) x = to;
        return t;
      };
      const Tri n1 = replace(F_[f1], a, mv);  // (m,b,c)
      const Tri n2 = replace(F_[f2], b, mv);  // (m,a,d)
      F_[f1] = replace(F_[f1], b, mv);        // (a,m,c)
      F_[f2] = replace(F_[f2], a, mv);        // (b,m,d)
      const int g1 = static_cast<int>(F_.size());
      F_.push_back(n1);
      falive_.push_back(1);
      const int g2 = static_cast<int>(F_.size());
      F_.push_back(n2);
      falive_.push_back(1);
      remove_vf(b, f1);
      vf_[b].push_back(g1);
      vf_[c].push_back(g1);
      remove_vf(a, f2);
      vf_[a].push_back(g2);
      vf_[d].push_back(g2);
      vf_[mv] = {f1, g1, f2, g2};
    }
  }

  void collapse_pass(double lo, double hi) {
    for (const auto& e : edges()) {
      int a = e.first, b = e.second;
      if (!valive_[a] || !valive_[b]) continue;
      if ((P_[a] - P_[b]).norm() >= lo) continue;
      if (locked_[a] && locked_[b]) continue;
      if (locked_[b]) std::swap(a, b);  // keep the locked one (a survives)
      int f1, f2;
      if (!edge_faces(a, b, f1, f2)) continue;
      const int c = third(F_[f1], a, b), d = third(F_[f2], a, b);
      const auto na = neighbors(a), nb = neighbors(b);
      std::vector<int> common;
      std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
      if (common.size() != 2) continue;
      if (!((common[0] == c && common[1] == d) || (common[0] == d && common[1] == c))) continue;
      if (na.size() + nb.size() - 4 < 3) continue;
      Vec3 p = locked_[a] ? P_[a] : Vec3(0.5 * (P_[a] + P_[b]));
      if (!locked_[a]) field_.project(p);
      bool ok = true;
      for (int v : na)
        if (v != b && (P_[v] - p).norm() > hi) ok = false;
      for (int v : nb)
        if (v != a && (P_[v] - p).norm() > hi) ok = false;
      if (!ok) continue;
      for (int f : vf_[a]) {
        if (f == f1 || f == f2) continue;
        if (!face_ok(F_[f], &p, a)) ok = false;
      }
      for (int f : vf_[b]) {
        if (f == f1 || f == f2) continue;
        Tri t = F_[f];
        for (int& x : t)
          if (x == b) x = a;
        if (!face_ok(t, &p, a)) ok = false;
      }
      if (!ok) continue;
      for (int f : {f1, f2}) {
        falive_[f] = 0;
        for (int x : F_[f]) remove_vf(x, f);
      }
      for (int f : vf_[b]) {
        for (int& x : F_[f])
          if (x == b) x = a;
        vf_[a].push_back(f);
      }
      vf_[b].clear();
      valive_[b] = 0;
      P_[a] = p;
    }
  }

  static double angle_at(const Vec3& p, const Vec3& q, const Vec3& r) {
    const Vec3 u = q - p, v = r - p;
    return std::atan2(u.cross(v).norm(), u.dot(v));
  }
  static double min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
    return std::min({angle_at(a, b, c), angle_at(b, c, a), angle_at(c, a, b)});
  }

  void flip_pass(bool delaunay) {
    for (const auto& e : edges()) {
      const int a = e.first, b = e.second;
      if (!valive_[a] || !valive_[b]) continue;
      int f1, f2;
      if (!edge_faces(a, b, f1, f2)) continue;
      const int c = third(F_[f1], a, b), d = third(F_[f2], a, b);
      if (c == d) continue;
      const auto na = neighbors(a), nb = neighbors(b), nc = neighbors(c);
      if (std::binary_search(nc.begin(), nc.end(), d)) continue;
      if (na.size() <= 3 || nb.size() <= 3) continue;
      // f1 contains a->b, so the quad is a, d, b, c (CCW) and the new faces (c,a,d), (d,b,c)
      // need f1 = (a,b,c) and f2 = (b,a,d) in rotation; build them explicitly.
      const Tri t1 = {c, a, d}, t2 = {d, b, c};
      bool want;
      if (delaunay) {
        const double before = std::min(min_angle(P_[a], P_[b], P_[c]), min_angle(P_[b], P_[a], P_[d]));
        const double after = std::min(min_angle(P_[c], P_[a], P_[d]), min_angle(P_[d], P_[b], P_[c]));
        want = after > before + 1e-9;
        if (want) {
          // keep the surface shape: the two new faces must be nearly coplanar with the old
          const Vec3 n1 = face_normal_raw(t1).normalized(), n2 = face_normal_raw(t2).normalized();
          if (n1.dot(n2) < 0.9) want = false;
        }
      } else {
        auto dev = [](int val) { return std::abs(val - 6); };
        const int va = static_cast<int>(na.size()), vb = static_cast<int>(nb.size()),
                  vc = static_cast<int>(nc.size()), vd = static_cast<int>(neighbors(d).size());
        const int before = dev(va) + dev(vb) + dev(vc) + dev(vd);
        const int after = dev(va - 1) + dev(vb - 1) + dev(vc + 1) + dev(vd + 1);
        want = after < before;
      }
      if (!want) continue;
      if (!face_ok(t1) || !face_ok(t2)) continue;
      F_[f1] = t1;
      F_[f2] = t2;
      remove_vf(a, f2);
      remove_vf(b, f1);
      vf_[c].push_back(f2);
      vf_[d].push_back(f1);
    }
  }

  void smooth_pass(int iterations, double step) {
    std::vector<Vec3> next;
    for (int it = 0; it < iterations; ++it) {
      next = P_;
      for (size_t v = 0; v < P_.size(); ++v) {
        if (!valive_[v] || locked_[v] || vf_[v].empty()) continue;
        Vec3 acc = Vec3::Zero();
        double wsum = 0;
        for (int f : vf_[v]) {
          const Tri& t = F_[f];
          const double ar = 0.5 * face_normal_raw(t).norm();
          acc += ar * (P_[t[0]] + P_[t[1]] + P_[t[2]]) / 3.0;
          wsum += ar;
        }
        if (wsum <= 0) continue;
        const Vec3 n = field_.gradient(P_[v]).normalized();
        Vec3 d = acc / wsum - P_[v];
        d -= n * n.dot(d);
        Vec3 q = P_[v] + step * d;
        field_.project(q);
        next[v] = q;
      }
      P_.swap(next);
    }
  }
};

double signed_volume(const std::vector<Vec3>& P, const std::vector<Tri>& F) {
  double v = 0;
  for (const Tri& t : F) v += P[t[0]].dot(P[t[1]].cross(P[t[2]])) / 6.0;
  return v;
}

}  // namespace

// ---------------------------------------------------------------------------------------

TriangleMesh icosphere(double radius, int target_vertices) {
  std::vector<Vec3> P;
  std::vector<Tri> F;
  unit_icosphere(icosphere_frequency(target_vertices), P, F);
  relax(P, F, 10, 0.5, [](Vec3& p) {
    p.normalize();
    return p;
  });
  for (Vec3& p : P) p *= radius;
  return to_mesh(P, F);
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
  return to_mesh(P, F);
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
  return to_mesh(P, F);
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
  return to_mesh(P, F);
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
  return to_mesh(P, F);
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
  return to_mesh(P, F);
}

double wavy_sheet_arclength(double width, double amplitude, double wavelength) {
  return make_arc_table(width, amplitude, wavelength).total;
}

TriangleMesh wavy_sheet(double width, double height, double amplitude, double wavelength,
                        int target_vertices) {
  std::vector<Vec3> P;
  std::vector<Tri> F;
  wavy_common(width, height, amplitude, wavelength, target_vertices, false, P, F);
  return to_mesh(P, F);
}

TriangleMesh wavy_sheet_flat_domain(double width, double height, double amplitude,
                                    double wavelength, int target_vertices) {
  std::vector<Vec3> P;
  std::vector<Tri> F;
  wavy_common(width, height, amplitude, wavelength, target_vertices, true, P, F);
  return to_mesh(P, F);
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
  return to_mesh(P, F);
}

namespace {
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
  for (const ArmShape& a : arms) {
    if (std::abs(a.bend) > 0.5 * kPi) throw std::invalid_argument("arms_body: |bend angle| must be <= pi/2");
    if (std::abs(a.elevation) > 0.25 * kPi) throw std::invalid_argument("arms_body: |elevation| must be <= pi/4");
    if (!(a.half_width > 0 && a.half_height > 0 && a.cap > 0 && a.length > 0))
      throw std::invalid_argument("arms_body: arm sizes must be positive");
    if (a.bend != 0 && !(a.length > field.s_mid + 0.5 * field.rho * std::abs(a.bend)))
      throw std::invalid_argument("arms_body: a bent arm must reach beyond its bend");
  }
  if (!(field.body_r > 0 && field.body_rz > 0 && field.body_rz_below > 0))
    throw std::invalid_argument("arms_body: body sizes must be positive");
  field.prepare();
  const int arm_count = field.arm_count();
  // bounding box from the body and sampled arm axes
  Vec3 lo(-field.body_r, -field.body_r, -std::max(field.body_rz, field.body_rz_below)), hi = -lo;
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
  for (const ArmShape& a : arms) thinnest = std::min({thinnest, 0.65 * a.half_width, a.half_height});
  const double h = std::min(0.06, thinnest / 3.0);
  Vec3 jitter;
  for (int k = 0; k < 3; ++k) jitter[k] = (uniform01(rng) - 0.5) * h;
  std::vector<Vec3> P;
  std::vector<Tri> F;
  marching_tets(field, lo, hi, h, jitter, P, F);
  Remesher rm(field, P, F);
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
    if (a.half_width != arms[0].half_width || a.half_height != arms[0].half_height || a.cap != arms[0].cap)
      rigid = 0;  // the arms differ: no part of them is a copy of another
  out.arm_tip_rigid_length = std::max(rigid, 0.0);
  return out;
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

// ---------------------------------------------------------------------------------------

namespace {
struct Builtin {
  ShapeInfo info;
  int default_target;
  std::function<TriangleMesh(int)> make;
};
const std::vector<Builtin>& builtins() {
  static const std::vector<Builtin> list = {
      {{"sphere", "Constant curvature: every disk maps onto every other (3-slippable everywhere)."},
       5000, [](int n) { return icosphere(1.0, n); }},
      {{"plane", "Flat patch with boundary: interior disks are 3-slippable."},
       5000, [](int n) { return plane_patch(2.0, 1.0, n); }},
      {{"cylinder", "Open tube: intrinsically flat, extrinsically curved (analysis must be intrinsic)."},
       5000, [](int n) { return cylinder(0.5, 2.0, n); }},
      {{"torus", "1-slippable: only the rotation about the axis (and mirrors) is an isometry."},
       6000, [](int n) { return torus(1.0, 0.35, n); }},
      {{"ellipsoid-revolution", "Ellipsoid of revolution (a == b): 1-slippable about its axis."},
       5000, [](int n) { return ellipsoid(1.0, 1.0, 0.6, n); }},
      {{"ellipsoid-triaxial", "Triaxial ellipsoid: 0-slippable, only discrete mirror symmetries."},
       5000, [](int n) { return ellipsoid(1.2, 0.9, 0.6, n); }},
      {{"cube", "Flat faces are 3-slippable; edges and corners break it (discrete symmetries)."},
       5000, [](int n) { return cube(1.0, n); }},
      {{"wavy-sheet", "Developable sinusoidal sheet: intrinsically flat, extrinsically curved."},
       5000, [](int n) { return wavy_sheet(2.0, 1.0, 0.1, 1.0, n); }},
      // 120 bumps of angular width 0.12 (about r/5 at r = 0.3 R): detail below the scale r,
      // which the paper (Section 5.2) says makes points 0-slippable. Broad bumps (width ~ r)
      // leave near-isometries below the discretization floor (measured: 1 % 0-slippable).
      {{"bumpy-sphere", "Random smooth bumps finer than r on a sphere: 0-slippable, no continuous symmetry."},
       12000, [](int n) { return bumpy_sphere(1.0, 120, 0.05, 1, n, 0.12); }},
      {{"arms", "Body with 5 identical straight arms: 0-slippable tips pair discretely."},
       6000, [](int n) { return arms_body(5, 1, n).mesh; }},
      {{"arms-bent", "5 identical arms each bent into its own pose: tips stay intrinsically congruent."},
       6000, [](int n) { return arms_body(5, 1, n, builtin_arm_bend_angles()).mesh; }},
      {{"tripod", "3 identical thin arms on a small hub (for r = 0.4 R): the tips pair discretely."},
       6000, [](int n) { return tripod(TripodArms::identical, 1, n).mesh; }},
      {{"tripod-distinct", "3 thin arms of distinct thickness on a small hub: no repeated parts at r = 0.4 R."},
       6000, [](int n) { return tripod(TripodArms::distinct, 1, n).mesh; }},
  };
  return list;
}
}  // namespace

std::vector<double> builtin_arm_bend_angles() { return {0.3, -0.45, 0.6, -0.75, 0.9}; }

std::vector<ShapeInfo> builtin_shapes() {
  std::vector<ShapeInfo> out;
  for (const auto& b : builtins()) out.push_back(b.info);
  return out;
}

TriangleMesh make_builtin_shape(const std::string& name, int target_vertices) {
  for (const auto& b : builtins())
    if (b.info.name == name) return b.make(target_vertices > 0 ? target_vertices : b.default_target);
  std::string names;
  for (const auto& b : builtins()) names += (names.empty() ? "" : ", ") + b.info.name;
  throw std::invalid_argument("unknown builtin shape '" + name + "'; valid names: " + names);
}

}  // namespace rsym
