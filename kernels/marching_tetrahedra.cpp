#include "kernels/marching_tetrahedra.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <Eigen/Geometry>

namespace rsym {

TriangleSoup marching_tetrahedra(const ImplicitSurface& surface, const Eigen::Vector3d& origin,
                                 const Eigen::Vector3d& upper, double spacing) {
  using Vec3 = Eigen::Vector3d;
  const double h = spacing;
  const int nx = static_cast<int>(std::ceil((upper.x() - origin.x()) / h)) + 1;
  const int ny = static_cast<int>(std::ceil((upper.y() - origin.y()) / h)) + 1;
  const int nz = static_cast<int>(std::ceil((upper.z() - origin.z()) / h)) + 1;
  auto gid = [&](int i, int j, int k) { return (static_cast<long long>(k) * ny + j) * nx + i; };
  auto gpos = [&](int i, int j, int k) { return Vec3(origin.x() + i * h, origin.y() + j * h, origin.z() + k * h); };
  std::vector<double> val(static_cast<size_t>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double v = surface.value(gpos(i, j, k));
        if (i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1) v = std::max(v, 1.0);
        val[static_cast<size_t>(gid(i, j, k))] = v;
      }
  std::map<std::pair<long long, long long>, int> edge_vertex;
  TriangleSoup out;
  std::vector<Vec3>& P = out.points;
  std::vector<SoupTriangle>& F = out.triangles;
  // The point on grid edge (a, b), a < b, created on first use.
  auto edge_point = [&](long long a, long long b, const Vec3& pa, const Vec3& pb) {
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
  // Cube corner c has offset (c & 1, (c >> 1) & 1, (c >> 2) & 1); every tet holds 0 and 7.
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
  return out;
}

}  // namespace rsym
