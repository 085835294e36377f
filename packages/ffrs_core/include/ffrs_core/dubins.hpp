/**
 * @file dubins.hpp
 * @brief Dubins curves: shortest forward-only paths of bounded curvature between two poses
 *        (L. E. Dubins, 1957; closed forms of Shkel & Lumelsky, 2001).
 */
#pragma once

#include <array>
#include <vector>

#include "ffrs_core/types.hpp"

namespace ffrs {

/// @brief One piece of a curvature-continuous-by-parts path: constant curvature over a length.
struct ArcSegment {
  double kappa = 0.0;   ///< [1/m] signed curvature, > 0 turns left
  double length = 0.0;  ///< [m] arc length (>= 0)
};

/// @brief Integrates one constant-curvature segment from `p` over `s` [m] (exact).
Pose2D propagate(const Pose2D& p, double kappa, double s);

/// @brief The six Dubins words.
enum class DubinsWord { kLSL, kRSR, kLSR, kRSL, kRLR, kLRL };

/// @brief A Dubins path: word and the three segment lengths [m].
struct DubinsPath {
  DubinsWord word = DubinsWord::kLSL;
  std::array<double, 3> lengths{};  ///< [m]
  double radius = 1.0;              ///< [m] turning radius
  bool valid = false;
  double length() const { return lengths[0] + lengths[1] + lengths[2]; }
  /// The three segments with signed curvature.
  std::array<ArcSegment, 3> segments() const;
};

/// @brief All feasible Dubins paths from a to b with turning radius `radius` [m], shortest first.
/// Returns the number written to `out` (0..6).
int dubins_all(const Pose2D& a, const Pose2D& b, double radius, std::array<DubinsPath, 6>* out);

/// @brief Shortest Dubins path (valid == false only for non-finite input).
DubinsPath dubins_shortest(const Pose2D& a, const Pose2D& b, double radius);

/// @brief Length [m] of the shortest Dubins path; a cheap call for heuristics (two atan2 far
///        from the goal, against seven for the six words' closed forms).
double dubins_distance(const Pose2D& a, const Pose2D& b, double radius);

/// @brief dubins_distance() with the cosine and sine of both headings given (a search that
///        turns its headings by rotations has them).
double dubins_distance(const Pose2D& a, double cos_a, double sin_a, const Pose2D& b, double cos_b,
                       double sin_b, double radius);

/// @brief The same length from the six words' closed forms (Shkel & Lumelsky), for tests.
double dubins_distance_reference(const Pose2D& a, const Pose2D& b, double radius);

}  // namespace ffrs
