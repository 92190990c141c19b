// A surface given as the zero set of a scalar field f (negative inside), as the marching
// tetrahedra and the isotropic remesher see it.
#pragma once

#include <Eigen/Core>

namespace rsym {

class ImplicitSurface {
 public:
  virtual ~ImplicitSurface() = default;

  // f(p): negative inside, positive outside, zero on the surface.
  virtual double value(const Eigen::Vector3d& p) const = 0;

  // Gradient of f at p by central differences (step 1e-6).
  virtual Eigen::Vector3d gradient(const Eigen::Vector3d& p) const;

  // Moves p onto the surface in place (up to 20 Newton steps p -= f g / |g|^2, stopping once
  // |f| < 1e-12) and returns the unit normal there (normalised gradient, pointing outside).
  virtual Eigen::Vector3d project(Eigen::Vector3d& p) const;
};

}  // namespace rsym
