/**
 * @file hose.hpp
 * @brief The hose laid by the hose-extension robot's rollback, from the coupling on the
 *        water-shooting robot's rear to the water source, and its checks (bend radius, length,
 *        collision).
 *
 * Model of the laid hose. The hose is coupled at the centre of the shooter's rear edge (the
 * target pose moved back by the rear overhang). The hose-extension robot stands behind the
 * shooter facing it, so it cannot lay the hose from its stop pose onwards: without reversing it
 * first drives forwards through a turn-around, and the polyline "coupling -> stop pose -> rollback
 * path" folds back on itself by 180 deg at the stop pose (unbounded curvature). While the robot
 * turns around, the hose between the coupling and the robot is dragged; it settles on the
 * ground along the robot's track from a touchdown point onwards. The laid hose is therefore:
 *
 *   coupling -> straight line -> circular arc of radius 1 / ((1 - arc_margin) kappa_max), joining
 *   the track tangentially at the touchdown point -> the rollback path from there to its end,
 *
 * with the straight and arc parts (the "connection") sampled in pieces of at most `max_piece`.
 * With an arc of zero angle the connection is the taut line from the coupling, tangent to the
 * track. The touchdown point is the EARLIEST rollback point (least hose dragged) for which, on
 * either side (arc turning left or right):
 * - the robot has driven at most `max_drag` before it (length of dragged track);
 * - the straight part is at most `max_straight` long and leaves the coupling within
 *   `coupling_max_angle` of the shooter's backward direction (never alongside or through it);
 * - the arc turns at most `max_arc_turn`; when no rollback point qualifies, the search is repeated
 *   with arcs up to `max_arc_turn_wide` (a hose that has to turn round itself, e.g. when the
 *   shooter's route ended in a loop and its rear faces away from the source);
 * - the connection crosses no blocked cell of the map, stays out of the shooter's rectangle and
 *   does not cross the rest of the track;
 * - the whole polyline keeps the bend limit: turning-angle curvature (bench formula) and Menger
 *   curvature below (1 - kappa_margin) kappa_max at every point;
 * - the whole polyline does not cross itself (the robot would drive over hose it has laid).
 * The rollback path itself is validated by the core planner (footprint, curvature, no reverse).
 */
#pragma once

#include <cstddef>
#include <string>

#include "ffrs_core/grid_map.hpp"
#include "ffrs_core/robot.hpp"
#include "ffrs_core/types.hpp"

namespace ffrs::coordinator {

/// @brief Limits of the laid hose.
struct HoseParams {
  double kappa_max = 0.2;  ///< [1/m] bend limit (5 m radius), no point may exceed it
  /// Relative margin below kappa_max that every point must keep (rounding of written paths).
  double kappa_margin = 1e-3;
  /// Relative margin of the connection arc: radius 1 / ((1 - arc_margin) kappa_max) [m], so that
  /// its sampled polyline stays below the limit.
  double arc_margin = 0.1;
  double max_piece = 0.5;  ///< [m] longest piece of the connection (the curvature spacing)
  double coupling_max_angle = 1.5707963267948966;  ///< [rad] straight part vs straight back
  double max_arc_turn = 1.5707963267948966;        ///< [rad] largest turn of the arc
  double max_arc_turn_wide = 3.141592653589793;    ///< [rad] the same, second pass
  double max_straight = 30.0;                      ///< [m] longest straight part
  double max_drag = 40.0;        ///< [m] longest track driven before the touchdown point
  double collision_step = 0.05;  ///< [m] sample spacing of the connection against the map
};

/// @brief The laid hose and what was checked.
struct LaidHose {
  bool ok = false;
  std::string reason;                 ///< why no valid hose line exists
  Path points;                        ///< coupling first, water-source end last; yaw = direction
  Point2 coupling{};                  ///< [m] centre of the shooter's rear edge
  std::size_t touchdown_index = 0;    ///< index into the rollback path of the touchdown point
  std::size_t connection_points = 0;  ///< points of `points` before the touchdown point
  double straight_length = 0.0;       ///< [m] coupling -> start of the arc
  double arc_turn = 0.0;              ///< [rad] turn of the arc (0: taut line)
  int arc_side = 0;                   ///< +1 arc turns left, -1 right, 0 no arc
  double connection_length = 0.0;     ///< [m] coupling -> touchdown point along the hose
  double dragged = 0.0;               ///< [m] track driven before the touchdown point
  double length = 0.0;                ///< [m] polyline length of `points`
  double max_kappa = 0.0;             ///< [1/m] largest turning-angle curvature (bench formula)
  double max_menger = 0.0;            ///< [1/m] largest Menger curvature
  /// Rollback points rejected as touchdown point, by the first failed condition (both sides),
  /// in the last pass.
  int rejected_angle = 0;      ///< straight part does not leave backwards
  int rejected_geometry = 0;   ///< coupling inside the arc's circle or arc turning too far
  int rejected_far = 0;        ///< straight part longer than max_straight
  int rejected_bend = 0;       ///< the polyline breaks the bend limit
  int rejected_collision = 0;  ///< the connection meets an obstacle or the shooter
  int rejected_crossing = 0;   ///< the connection crosses the track, or the hose crosses itself
  bool self_crossing = false;  ///< some candidate hose crossed itself
};

/// @brief Centre of the shooter's rear edge at `pose`: the hose coupling [m].
Point2 coupling_point(const Footprint& shooter, const Pose2D& pose);

/**
 * @brief Largest turning-angle curvature of a polyline (bench README: the angle between a
 *        segment and the next over the length of the first) and the largest Menger curvature.
 * @return false when a segment is degenerate (< 1e-9 m); the maxima are then +infinity
 */
bool polyline_curvature(const Path& points, double* max_kappa, double* max_menger);

/// @brief True when the closed segments a-b and c-d intersect.
bool segments_intersect(Point2 a, Point2 b, Point2 c, Point2 d);

/**
 * @brief True when two non-adjacent segments of the polyline intersect (the hose would lie
 *        across itself, and the robot would drive over hose it has already laid).
 * @return the index of the later segment of the first crossing found in `at` (if not null)
 */
bool polyline_self_intersects(const Path& points, std::size_t* at = nullptr);

/**
 * @brief Lays the hose along a rollback path (see the file comment for the model).
 * @param shooter_pose  the shooter at its target (rear-axle pose) [m, rad]
 * @param shooter       the shooter's footprint
 * @param rollback      the hose robot's validated rollback path, stop pose first
 * @param map           the original map (without the shooter), for the connection
 */
LaidHose lay_hose(const Pose2D& shooter_pose, const Footprint& shooter, const Path& rollback,
                  const GridMap& map, const HoseParams& params);

}  // namespace ffrs::coordinator
