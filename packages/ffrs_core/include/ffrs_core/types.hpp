/**
 * @file types.hpp
 * @brief Basic geometric types of the planning core: points, poses and paths in the map frame.
 */
#pragma once

#include <cmath>
#include <vector>

namespace ffrs {

/// @brief A point in the map frame, [m].
struct Point2 {
  double x = 0.0;  ///< [m]
  double y = 0.0;  ///< [m]
};

/// @brief A planar pose in the map frame: rear-axle centre [m] and heading [rad].
struct Pose2D {
  double x = 0.0;    ///< [m]
  double y = 0.0;    ///< [m]
  double yaw = 0.0;  ///< [rad], counter-clockwise from +x
};

/// @brief A path: poses from the exact start to the exact goal, spaced at most 1 m.
using Path = std::vector<Pose2D>;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

/// @brief std::fmod(a, kTwoPi), bit for bit, without the library call for |a| < 4 pi (where the
/// remainder is a or a -/+ kTwoPi, both exact by Sterbenz's lemma); other values use std::fmod.
inline double fmod_two_pi(double a) {
  if (a >= kTwoPi) return a < 2.0 * kTwoPi ? a - kTwoPi : std::fmod(a, kTwoPi);
  if (a <= -kTwoPi) {
    if (a <= -2.0 * kTwoPi) return std::fmod(a, kTwoPi);
    const double r = a + kTwoPi;
    return r == 0.0 ? -0.0 : r;  // the remainder keeps the sign of a
  }
  return a;  // also NaN, as std::fmod would return it
}

/// @brief Wraps an angle to (-pi, pi] [rad].
inline double normalize_angle(double a) {
  a = fmod_two_pi(a + kPi);
  if (a <= 0.0) a += kTwoPi;
  return a - kPi;
}

/// @brief Wraps an angle to [0, 2 pi) [rad].
inline double mod2pi(double a) {
  a = fmod_two_pi(a);
  if (a < 0.0) a += kTwoPi;
  return a;
}

/// @brief True when every coordinate of the pose is finite.
inline bool is_finite(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

}  // namespace ffrs
