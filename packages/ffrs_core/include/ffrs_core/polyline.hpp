/**
 * @file polyline.hpp
 * @brief Discrete curvature and arc length of a polyline (positions only, the yaw is ignored):
 *        the one definition used by the smoother, the planner, the CSV and SVG writers and the
 *        tools. (path_metrics.hpp's checker re-computes its own on purpose.)
 */
#pragma once

#include <vector>

#include "ffrs_core/types.hpp"

namespace ffrs {

/// @brief [m] A segment shorter than this has no direction (e.g. a duplicated point).
inline constexpr double kDegenerateSegment = 1e-9;

/**
 * @brief Unsigned discrete curvature at every point of a polyline [1/m].
 *
 * At an interior point i: kappa_i = dphi_i / |x_i - x_{i-1}|, with dphi_i in [0, pi] the angle
 * between the segments x_{i-1} -> x_i and x_i -> x_{i+1} (the paper's eq. 2-3, the benchmark's
 * definition). The first and last points get 0. An interior point next to a degenerate segment
 * (shorter than kDegenerateSegment) has no defined angle and gets +infinity, so that it counts
 * as over any curvature limit.
 * @return one value per point (empty for an empty polyline)
 */
std::vector<double> discrete_curvature(const std::vector<Point2>& x);
/// @brief discrete_curvature() of the positions of a path [1/m].
std::vector<double> discrete_curvature(const Path& path);

/// @brief Menger curvature at every point of a path [1/m]: 1 / the radius of the circle through
/// the point and its two neighbours, 2 |a x b| / (|a| |b| |a + b|) for the segments a, b; 0 at
/// both ends, +infinity where a segment is degenerate or the neighbours coincide.
std::vector<double> menger_curvature(const Path& path);

/// @brief Cumulative arc length at every point, starting with 0 [m].
std::vector<double> cumulative_arc_length(const std::vector<Point2>& x);
/// @brief cumulative_arc_length() of the positions of a path [m].
std::vector<double> cumulative_arc_length(const Path& path);

/// @brief Total length of the polyline [m] (0 with fewer than two points); the last entry of
/// cumulative_arc_length(), summed in the same order.
double polyline_length(const std::vector<Point2>& x);
/// @brief polyline_length() of the positions of a path [m].
double polyline_length(const Path& path);

}  // namespace ffrs
