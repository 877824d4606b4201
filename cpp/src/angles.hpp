#pragma once
// Angles in radians, wrapped: the one definition the library's sources share.
#include <cmath>

namespace bevplan::detail {

/// The angle in (-pi, pi].
inline double wrap_angle(double a) {
  a = std::fmod(a, 2 * M_PI);
  if (a <= -M_PI) a += 2 * M_PI;
  if (a > M_PI) a -= 2 * M_PI;
  return a;
}

/// The angle in [0, 2 pi); a hair below 2 pi is 0, so rounding never adds a full loop.
inline double wrap_positive(double a) {
  a = std::fmod(a, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a > 2 * M_PI - 1e-10 ? 0.0 : a;
}

}  // namespace bevplan::detail
