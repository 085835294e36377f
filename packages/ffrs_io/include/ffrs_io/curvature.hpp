/**
 * @file curvature.hpp
 * @brief Discrete curvature and arc length of a polyline path, as reported in plots and CSVs.
 */
#pragma once

#include <vector>

#include "ffrs_core/types.hpp"

namespace ffrs::io {

/**
 * @brief Unsigned discrete curvature at every point of a path [1/m].
 *
 * At an interior point i: kappa_i = dphi_i / |x_i - x_{i-1}|, with dphi_i in [0, pi] the angle
 * between the segments x_{i-1} -> x_i and x_i -> x_{i+1} (the benchmark's definition, the paper's
 * curvature term). Only positions are used, not the yaw. The first and last points get 0. An
 * interior point next to a degenerate segment (shorter than 1e-9 m, e.g. a duplicated point) has
 * no defined angle and gets +infinity, as in ffrs_core's path checker, so it shows as a violation.
 * @return one value per pose (empty for an empty path)
 */
std::vector<double> discrete_curvature(const ffrs::Path& path);

/// @brief Cumulative arc length at every point, starting with 0 [m].
std::vector<double> cumulative_arc_length(const ffrs::Path& path);

}  // namespace ffrs::io
