// Angles in a tangent frame: the one definition of 2 pi and of wrapping into [0, 2 pi).
#pragma once

#include <cmath>

namespace rsym {

constexpr double kPi = 3.14159265358979323846264338327950288;
constexpr double kTwoPi = 6.283185307179586476925286766559;

// a wrapped into [0, 2 pi). A tiny negative a, whose a + 2 pi rounds to 2 pi, maps to 0.
inline double wrap_angle(double a) {
  a = std::fmod(a, kTwoPi);
  if (a < 0) a += kTwoPi;
  if (a >= kTwoPi) a -= kTwoPi;
  return a;
}

// Difference b - a of two angles, wrapped into (-pi, pi].
inline double angle_difference(double a, double b) {
  double d = std::fmod(b - a, kTwoPi);
  if (d > kPi) d -= kTwoPi;
  if (d <= -kPi) d += kTwoPi;
  return d;
}

}  // namespace rsym
