/**
 * @file validation.hpp
 * @brief Checks a path against every constraint before it leaves the planner: curvature at every
 *        point (paper eq. 2-3 and the Menger curvature), footprint collision along each segment,
 *        no reverse motion or cusp, point spacing, exact start and goal.
 */
#pragma once

#include <string>

#include "ffrs_core/collision_checker.hpp"
#include "ffrs_core/types.hpp"

namespace ffrs {

/// @brief Limits a path must satisfy.
struct ValidationParams {
  double kappa_max = 0.2;            ///< [1/m] no point may exceed it (strict)
  double max_spacing = 1.0;          ///< [m] longest segment
  double position_tolerance = 1e-6;  ///< [m] first/last point vs start/goal
  double collision_step = 0.05;      ///< [m] footprint poses along each segment
  double max_heading_error = 0.1;    ///< [rad] first/last segment vs start/goal yaw
};

/// @brief What validation found; `ok` is true only when nothing failed.
struct ValidationReport {
  bool ok = false;
  std::string reason;       ///< first failure, human-readable
  double max_kappa = 0.0;   ///< [1/m] max of the turning-angle curvature (eq. 2)
  double max_menger = 0.0;  ///< [1/m] max Menger curvature 4A/(abc)
  int over_kappa_points = 0;
  bool collision = false;
  bool reverse = false;
  double max_segment = 0.0;          ///< [m]
  double start_heading_error = 0.0;  ///< [rad] first segment vs start yaw
  double goal_heading_error = 0.0;   ///< [rad] last segment vs goal yaw
};

/// @brief Validates `path` with `checker` (its margin applies) and `params`.
ValidationReport validate_path(const Path& path, const Pose2D& start, const Pose2D& goal,
                               const CollisionChecker& checker, const ValidationParams& params);

/// @brief Sets each interior yaw to the bisector of its two segments and the end yaws to the
///        given start and goal headings.
void assign_yaws(Path* path, double start_yaw, double goal_yaw);

}  // namespace ffrs
