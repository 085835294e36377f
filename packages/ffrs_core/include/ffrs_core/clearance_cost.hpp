/**
 * @file clearance_cost.hpp
 * @brief Soft clearance cost of the search: the footprint's distance to the nearest obstacle,
 *        estimated from the distance field, and an extra cost per metre driven that grows as it
 *        falls below a desired clearance.
 *
 * The estimate is the clearance of the bench README's metric: the largest margin by which the
 * rectangle can grow on every side (length + 2m, width + 2m) before it meets a blocked cell,
 * i.e. min over cells of max(|u| - L/2, |v| - W/2) minus the cell's half extent, with (u, v)
 * the cell centre in the rectangle's frame (so at a corner it is stricter than the Euclidean
 * distance). The cells taken are the blocked cells nearest (DistanceField::nearest_obstacle)
 * to the cells of samples of the outline (its corners and points at most 1 m apart along each
 * side), so the estimate can be off by about a cell's half diagonal. It is a cost term, not a
 * collision test: collisions stay with CollisionChecker.
 *
 * Cost (the form of Nav2 Smac's cost_penalty over an inflated costmap and of the distance cost
 * of Autoware's freespace planner): per metre driven at clearance c,
 *   1 + w ((d - c) / d)^2   for c < d,   1 otherwise,
 * with d the desired clearance [m] and w the weight (c is clamped to >= 0), plus an optional
 * tight band for the grazes a path-level minimum clearance counts,
 *   w_t ((t - c) / t)^2   for c < t,
 * with t the tight clearance [m] (t <= d) and w_t its weight. Heuristics that ignore it stay
 * admissible (the extra cost is >= 0).
 */
#pragma once

#include <memory>
#include <vector>

#include "ffrs_core/collision_checker.hpp"
#include "ffrs_core/robot.hpp"

namespace ffrs {

/// @brief Extra cost per metre driven at clearance c [m] (see the file comment):
///        w ((d - c) / d)^2 below d plus w_t ((t - c) / t)^2 below t, with t taken as at
///        most d; 0 when d <= 0.
double clearance_penalty(double c, double desired, double weight, double tight = 0.0,
                         double tight_weight = 0.0);

/// @brief Soft clearance cost (see the file comment).
class ClearanceCost {
 public:
  /// @param desired  desired clearance d [m]; 0 turns the cost off
  /// @param weight   extra cost w per metre at zero clearance, a fraction of the length
  /// @param tight    tight clearance t [m] of the second band (0: none; at most desired, as in
  ///                 clearance_penalty())
  /// @param tight_weight  its extra cost w_t per metre at zero clearance
  ClearanceCost(std::shared_ptr<const MapContext> map, const Footprint& footprint, double desired,
                double weight, double tight = 0.0, double tight_weight = 0.0);

  bool enabled() const { return desired_ > 0.0 && (weight_ > 0.0 || tight_weight_ > 0.0); }
  double desired() const { return desired_; }  ///< [m]

  /// Estimated clearance [m] of the bare footprint at the rear-axle pose (heading as cos, sin).
  double clearance(double x, double y, double c, double s) const;
  /// Extra cost per metre driven at the pose: w ((d - c) / d)^2 below d, else 0.
  double penalty(double x, double y, double c, double s) const;
  /// Penalty of an estimated clearance [m].
  double penalty_of(double clearance) const;

 private:
  std::shared_ptr<const MapContext> map_;
  double desired_, weight_;
  double tight_ = 0.0, tight_weight_ = 0.0;
  double centre_offset_ = 0.0;              ///< [m] rectangle centre ahead of the rear axle
  double circ_r_ = 0.0;                     ///< [m] circumscribed radius of the rectangle
  double half_len_ = 0.0, half_wid_ = 0.0;  ///< [m] half extents of the rectangle
  std::vector<Point2> outline_;             ///< samples of the outline in the rear-axle frame [m]
};

}  // namespace ffrs
