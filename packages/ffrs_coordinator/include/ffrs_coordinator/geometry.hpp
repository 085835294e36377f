/**
 * @file geometry.hpp
 * @brief Geometry helpers of the fleet coordinator: oriented robot rectangles and their exact
 *        overlap test (separating axes), arc-length lookups on paths, and rasterizing a
 *        rectangle into a copy of an occupancy grid.
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ffrs_core/grid_map.hpp"
#include "ffrs_core/robot.hpp"
#include "ffrs_core/types.hpp"

namespace ffrs::coordinator {

/// @brief An oriented rectangle in the map frame.
struct OrientedRect {
  Point2 center{};           ///< [m] centre of the rectangle
  double yaw = 0.0;          ///< [rad] direction of the length axis
  double half_length = 0.0;  ///< [m] half extent along the yaw
  double half_width = 0.0;   ///< [m] half extent across the yaw
};

/**
 * @brief The footprint rectangle of a robot at a rear-axle pose.
 * @param inflation  added on every side [m] (>= 0)
 */
OrientedRect footprint_rect(const Footprint& footprint, const Pose2D& pose, double inflation = 0.0);

/// @brief The four corners of the rectangle, counter-clockwise [m].
std::vector<Point2> corners(const OrientedRect& r);

/**
 * @brief Exact overlap test of two oriented rectangles by the separating-axis theorem.
 *
 * The four edge normals of the two rectangles are the only candidate axes. Touching (a gap of
 * exactly 0 on every axis) counts as overlap, like the core's collision checker. That checker
 * (ffrs_core/collision_checker.hpp) tests a footprint against grid cells, axis-aligned squares
 * whose projections it folds into its hot loop; this test is for two robots' footprints, and
 * rect_separation() also gives their gap. The independent checker in ffrs_core/path_metrics.hpp
 * keeps a test of its own on purpose.
 * @return true when the closed rectangles intersect
 */
bool rects_overlap(const OrientedRect& a, const OrientedRect& b);

/**
 * @brief Smallest separation of two rectangles along the separating axes [m].
 *
 * The largest gap over the four candidate axes: > 0 when the rectangles are apart (a lower bound
 * of their Euclidean distance, exact when the closest features are parallel edges), <= 0 when
 * they overlap.
 */
double rect_separation(const OrientedRect& a, const OrientedRect& b);

/// @brief True when the point lies inside or on the rectangle.
bool rect_contains(const OrientedRect& r, Point2 p);

/// @brief Cumulative arc length at every point of a path, starting at 0 [m]
/// (ffrs::io::cumulative_arc_length).
std::vector<double> arc_lengths(const Path& path);

/// @brief Polyline length of a path [m].
double path_length(const Path& path);

/**
 * @brief Pose at arc length `s` [m] along a path (clamped to [0, length]).
 *
 * The position is interpolated linearly on the segment containing `s`; the heading is the
 * segment's direction inside a segment and the stored yaw exactly at a point.
 * @param s_at  arc_lengths(path), precomputed
 * @param hint  optional segment index to start the search from (monotone sweeps); updated
 */
Pose2D pose_at(const Path& path, const std::vector<double>& s_at, double s,
               std::size_t* hint = nullptr);

/// @brief Index of the last point whose arc length is <= s + 1e-9 [m] (0 for s < 0).
std::size_t index_at_or_before(const std::vector<double>& s_at, double s);

/// @brief Sets to 1 the entries of `cells` (a copy of map.cells()) of every cell whose square
/// overlaps `rect`.
void mark_rect(const GridMap& map, const OrientedRect& rect, std::vector<std::uint8_t>* cells);

/**
 * @brief A copy of `map` in which every cell whose square overlaps `rect` is blocked.
 * @return the new grid, or std::nullopt with `error` set when the grid cannot be created
 */
std::optional<GridMap> block_rect(const GridMap& map, const OrientedRect& rect, std::string* error);

/**
 * @brief True when every point sampled every `step` [m] along a->b (both ends included) lies in
 * a free cell of `map` (a thin line, e.g. the hose, against the grid).
 */
bool line_free(const GridMap& map, Point2 a, Point2 b, double step = 0.05);

}  // namespace ffrs::coordinator
