#include "kernels/isotropic_remeshing.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <Eigen/Geometry>

namespace rsym {
namespace {

using Vec3 = Eigen::Vector3d;
using Tri = SoupTriangle;

// The vertex of t that is neither a nor b.
int third(const Tri& t, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (t[k] != a && t[k] != b) return t[k];
  return -1;
}

double angle_at(const Vec3& p, const Vec3& q, const Vec3& r) {
  const Vec3 u = q - p, v = r - p;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

double min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::min({angle_at(a, b, c), angle_at(b, c, a), angle_at(c, a, b)});
}

}  // namespace

IsotropicRemesher::IsotropicRemesher(const ImplicitSurface& surface, std::vector<Vec3> points,
                                     std::vector<Tri> triangles)
    : surface_(surface), P_(std::move(points)), F_(std::move(triangles)) {
  valive_.assign(P_.size(), 1);
  falive_.assign(F_.size(), 1);
  locked_.assign(P_.size(), 0);
  vf_ = vertex_triangles(static_cast<int>(P_.size()), F_);
}

void IsotropicRemesher::project_all() {
  for (size_t v = 0; v < P_.size(); ++v)
    if (valive_[v] && !locked_[v]) surface_.project(P_[v]);
}

void IsotropicRemesher::iterate(double L, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    split_pass(4.0 / 3.0 * L);
    collapse_pass(0.8 * L, 4.0 / 3.0 * L);
    flip_pass(false);
    smooth_pass(3, 0.5);
  }
}

void IsotropicRemesher::finish(int rounds) {
  for (int r = 0; r < rounds; ++r) {
    flip_pass(true);
    smooth_pass(2, 0.5);
  }
  flip_pass(true);
}

int IsotropicRemesher::alive_vertices() const {
  return static_cast<int>(std::count(valive_.begin(), valive_.end(), 1));
}

double IsotropicRemesher::area() const {
  double a = 0;
  for (size_t f = 0; f < F_.size(); ++f)
    if (falive_[f]) a += face_normal_raw(F_[f]).norm() * 0.5;
  return a;
}

int IsotropicRemesher::nearest_vertex(const Vec3& p) const {
  int best = -1;
  double bd = 1e300;
  for (size_t v = 0; v < P_.size(); ++v)
    if (valive_[v] && (P_[v] - p).squaredNorm() < bd) {
      bd = (P_[v] - p).squaredNorm();
      best = static_cast<int>(v);
    }
  return best;
}

void IsotropicRemesher::lock_at(int v, const Vec3& p) {
  P_[v] = p;
  locked_[v] = 1;
}

TriangleMesh IsotropicRemesher::compact(std::vector<int>& remap) const {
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
  return to_triangle_mesh(P, F);
}

Vec3 IsotropicRemesher::face_normal_raw(const Tri& t) const {
  return (P_[t[1]] - P_[t[0]]).cross(P_[t[2]] - P_[t[0]]);
}

// A face is acceptable when non-degenerate and roughly aligned with the surface normal.
bool IsotropicRemesher::face_ok(const Tri& t, const Vec3* override_v, int override_id) const {
  auto pos = [&](int v) -> const Vec3& { return v == override_id ? *override_v : P_[v]; };
  const Vec3 a = pos(t[0]), b = pos(t[1]), c = pos(t[2]);
  const Vec3 n = (b - a).cross(c - a);
  const double nn = n.norm();
  const double e2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  if (nn < 1e-3 * e2) return false;  // sliver
  const Vec3 g = surface_.gradient((a + b + c) / 3.0).normalized();
  return n.dot(g) / nn > 0.3;
}

void IsotropicRemesher::remove_vf(int v, int f) {
  auto& l = vf_[v];
  l.erase(std::remove(l.begin(), l.end(), f), l.end());
}

// Faces containing directed edge a->b and b->a; false unless exactly one of each and no
// other face uses the edge.
bool IsotropicRemesher::edge_faces(int a, int b, int& f1, int& f2) const {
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

std::vector<int> IsotropicRemesher::neighbors(int v) const {
  std::vector<int> n;
  for (int f : vf_[v])
    for (int k = 0; k < 3; ++k)
      if (F_[f][k] != v) n.push_back(F_[f][k]);
  std::sort(n.begin(), n.end());
  n.erase(std::unique(n.begin(), n.end()), n.end());
  return n;
}

std::vector<std::pair<int, int>> IsotropicRemesher::edges() const {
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

void IsotropicRemesher::split_pass(double hi) {
  for (const auto& e : edges()) {
    const int a = e.first, b = e.second;
    if ((P_[a] - P_[b]).norm() <= hi) continue;
    int f1, f2;
    if (!edge_faces(a, b, f1, f2)) continue;
    const int c = third(F_[f1], a, b), d = third(F_[f2], a, b);
    Vec3 m = 0.5 * (P_[a] + P_[b]);
    surface_.project(m);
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

void IsotropicRemesher::collapse_pass(double lo, double hi) {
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
    if (!locked_[a]) surface_.project(p);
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

void IsotropicRemesher::flip_pass(bool delaunay) {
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

void IsotropicRemesher::smooth_pass(int iterations, double step) {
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
      const Vec3 n = surface_.gradient(P_[v]).normalized();
      Vec3 d = acc / wsum - P_[v];
      d -= n * n.dot(d);
      Vec3 q = P_[v] + step * d;
      surface_.project(q);
      next[v] = q;
    }
    P_.swap(next);
  }
}

}  // namespace rsym
