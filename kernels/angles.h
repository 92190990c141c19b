// Angles in a tangent frame: the one definition of 2 pi and of wrapping into [0, 2 pi).
#pragma once

#include <cmath>

namespace rsym {

constexpr double kPi = 3.14159265358979323846264338327950288;
constexpr double kTwoPi = 6.283185307179586476925286766559;

// a wrapped into [0, 2 pi]: the remainder of a turn, plus a turn when negative. A tiny
// negative a gives 2 pi itself (a + 2 pi rounds up to it); the geodesic directions and the
// growth's frame offsets are stored that way, and every use of them is periodic.
inline double wrap_angle(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}

// a wrapped into [0, 2 pi) strictly: wrap_angle with 2 pi mapped to 0, for angles that are
// compared or clustered as values (the candidate alignments).
inline double wrap_angle_below_two_pi(double a) {
  a = wrap_angle(a);
  return a >= kTwoPi ? a - kTwoPi : a;
}

// Difference b - a of two angles, wrapped into (-pi, pi].
inline double angle_difference(double a, double b) {
  double d = std::fmod(b - a, kTwoPi);
  if (d > kPi) d -= kTwoPi;
  if (d <= -kPi) d += kTwoPi;
  return d;
}

}  // namespace rsym
