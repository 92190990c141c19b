#include "kernels/implicit_surface.h"

#include <cmath>

namespace rsym {

Eigen::Vector3d ImplicitSurface::gradient(const Eigen::Vector3d& p) const {
  const double h = 1e-6;
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d pp = p, pm = p;
    pp[a] += h;
    pm[a] -= h;
    g[a] = (value(pp) - value(pm)) / (2 * h);
  }
  return g;
}

Eigen::Vector3d ImplicitSurface::project(Eigen::Vector3d& p) const {
  Eigen::Vector3d g = gradient(p);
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

}  // namespace rsym
