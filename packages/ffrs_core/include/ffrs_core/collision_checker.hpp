/**
 * @file collision_checker.hpp
 * @brief Footprint collision checking against a GridMap.
 *
 * Three-stage test per pose: (1) the circumscribed circle of the (inflated) rectangle is clear
 * by a lower bound on the obstacle distance taken from the DistanceField -> free; (2) the cell
 * under the footprint centre is blocked -> collision; (3) otherwise an exact separating-axis test
 * of the oriented rectangle against every blocked cell square in its bounding box. Touching
 * counts as collision, leaving the map counts as collision. Thread-safe (const only).
 */
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "ffrs_core/distance_field.hpp"
#include "ffrs_core/grid_map.hpp"
#include "ffrs_core/robot.hpp"
#include "ffrs_core/types.hpp"

namespace ffrs {

/// @brief Cells whose distance-field value reaches a clearance, and their 8-connected
/// components (diagonal steps only between two traversable orthogonal neighbours).
struct Traversability {
  double clearance = 0.0;               ///< [m]
  std::vector<std::uint8_t> pass;       ///< 1 = traversable, row-major like GridMap
  std::vector<std::int32_t> component;  ///< component id, -1 for non-traversable cells
};

/// @brief A map with its distance field, shared read-only by planners and threads.
struct MapContext {
  /// Builds the distance field for `map`.
  explicit MapContext(GridMap map);
  GridMap grid;
  DistanceField distance;

  /// Traversable cells for a clearance [m], computed once per clearance and shared
  /// (thread-safe).
  std::shared_ptr<const Traversability> traversability(double clearance) const;

 private:
  mutable std::mutex mu_;
  mutable std::map<double, std::shared_ptr<const Traversability>> trav_;
};

/// @brief Exact footprint-vs-grid test with a distance-field fast path.
class CollisionChecker {
 public:
  /// @param margin  inflation of the footprint on every side [m] (>= 0)
  CollisionChecker(std::shared_ptr<const MapContext> map, const Footprint& footprint,
                   double margin);

  /// True when the inflated footprint at `pose` overlaps no blocked cell and stays in the map.
  bool pose_free(const Pose2D& pose) const;
  bool pose_free(double x, double y, double yaw) const;
  /// Same with the heading given as its cosine and sine (saves the trigonometry in hot loops).
  bool pose_free_cs(double x, double y, double cos_yaw, double sin_yaw) const;
  /// Same; when the distance field alone proves the pose free, `clearance` receives a lower
  /// bound [m] > 0 on the footprint's distance to every blocked cell and the map's edge (as
  /// clearance_bound()), otherwise 0. Lets a caller skip the poses of a motion that moves every
  /// footprint point less than that.
  bool pose_free_clearance(double x, double y, double cos_yaw, double sin_yaw,
                           double* clearance) const;

  /// Lower bound [m] on the distance from the inflated footprint at the pose (heading given as
  /// cosine and sine) to every blocked cell and to the map's edge, from the distance field and
  /// the circumscribed circle; 0 or less when it cannot tell. Every pose the footprint reaches by
  /// moving each of its points less than this is free.
  double clearance_bound(double x, double y, double cos_yaw, double sin_yaw) const;
  /// Largest distance [m] from the rear-axle point (the pose) to a point of the inflated
  /// footprint.
  double corner_radius() const { return corner_r_; }

  /// Poses every `step` [m] (and both ends) along the straight segment a->b, each with the
  /// segment's heading; true when all are free. This is the bench README's collision metric.
  bool segment_free(Point2 a, Point2 b, double step) const;

  /// Distance [m] from the point to the nearest blocked cell centre and that centre.
  double obstacle_distance(double x, double y, Point2* nearest) const;

  const MapContext& map() const { return *map_; }
  double margin() const { return margin_; }
  const Footprint& footprint() const { return footprint_; }

 private:
  bool exact_free(double cx, double cy, double c, double s) const;
  /// The footprint rectangle's centre for a pose, whether its cell is free and inside, the
  /// distance-field room [m] of the circumscribed circle there (before the centre's offset from
  /// its cell centre) and that offset squared [m^2].
  struct CentreRoom {
    double cx = 0.0, cy = 0.0, room = 0.0, off2 = 0.0;
    bool inside = false;
  };
  CentreRoom centre_room(double x, double y, double c, double s) const;

  std::shared_ptr<const MapContext> map_;
  Footprint footprint_;
  double margin_;
  double half_len_;    // [m] inflated half length
  double half_wid_;    // [m] inflated half width
  double center_off_;  // [m] rectangle centre ahead of the rear axle
  double circ_r_;      // [m] circumscribed radius of the inflated rectangle
  double corner_r_;    // [m] farthest point of the inflated rectangle from the rear axle
};

}  // namespace ffrs
