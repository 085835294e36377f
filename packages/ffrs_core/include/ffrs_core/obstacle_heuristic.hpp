/**
 * @file obstacle_heuristic.hpp
 * @brief Obstacle-aware 2-D cost-to-goal for hybrid A* (Dolgov et al., 2010, "non-holonomic
 *        without obstacles / holonomic with obstacles" heuristic), computed lazily.
 *
 * A reverse resumable A* (Silver, 2005) runs from the goal cell towards the start cell on the
 * 8-connected grid of cells whose clearance is at least `clearance`; a query for a cell that is
 * not settled yet resumes the search until it is. Work is proportional to the region the hybrid
 * search touches, not to the map's area. Storage is allocated once per map and invalidated per
 * goal with a generation stamp, never cleared.
 *
 * On maps finer than the requested heuristic cell, the search runs on blocks of f x f map cells
 * (f = floor(cell / resolution)); a block is traversable when any of its map cells is. Every
 * 8-connected path of map cells then maps to one of blocks, so "unreachable" on blocks still
 * holds on the map, and the work drops by about f^2.
 */
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "ffrs_core/collision_checker.hpp"

namespace ffrs {

/// @brief Lazily evaluated shortest 8-connected grid distance [m] to the goal cell.
class ObstacleHeuristic {
 public:
  static constexpr double kUnreachable = std::numeric_limits<double>::infinity();

  /// @param clearance  minimum distance-field value [m] of a traversable cell
  /// @param cell       heuristic cell [m]; at most the map resolution keeps the map's cells
  ObstacleHeuristic(std::shared_ptr<const MapContext> map, double clearance, double cell = 0.0);

  /// Starts a new goal. Cheap: O(1) plus the search it will do on demand.
  void reset(Point2 goal, Point2 start);

  /// Grid distance [m] from the cell containing (x, y) to the goal cell; kUnreachable when the
  /// goal cannot be reached on the grid. Cells below the clearance take the best traversable
  /// neighbour within two cells plus the step to it.
  /// (Cells here are the heuristic's: blocks of f x f map cells, see above.)
  double cost(double x, double y);

  /// Number of cells settled since reset() (work measure).
  std::size_t settled() const { return settled_; }

  /// False when the two points lie in different traversable components (then no grid path
  /// exists and cost() would flood the goal's component to find that out). O(1).
  bool connected(double ax, double ay, double bx, double by) const;

  /// Edge [m] of the heuristic's cells (a multiple of the map resolution).
  double cell_size() const { return res_; }

  /// Charges the soft clearance cost of the search (clearance_cost.hpp) on the grid too: a step
  /// costs its length times 1 + the mean of its two cells' penalties, a cell's penalty being
  /// weight ((desired - c) / desired)^2 for the clearance estimate c = (distance-field value of
  /// the cell) - `lateral` [m] below `desired` [m] (the robot's half width: the clearance of a
  /// footprint beside an obstacle). Cells within `end_zone` [m] of the start or the goal are not
  /// charged, as in the search. The tight band (`tight` [m], `tight_weight`) as in
  /// clearance_penalty(). Takes effect at the next reset(); desired 0 turns it off.
  void set_clearance_cost(double desired, double weight, double lateral, double end_zone,
                          double tight = 0.0, double tight_weight = 0.0);
  /// Charges the clearance cost set above (true, the default) or not; takes effect at the next
  /// reset() (a search without the cost, see HybridAStar::search).
  void set_clearance_charged(bool on) { charged_ = on; }

 private:
  double settle(int idx);  // resumes the search until idx is closed
  bool traversable(int idx) const { return pass_[idx] != 0; }
  int cell_x(double x) const;  // heuristic cell column of x [m] (may be out of range)
  int cell_y(double y) const;
  // Component of the map cell containing (x, y), or of a traversable map cell within two map
  // cells; -1.
  std::int32_t component_near(double x, double y) const;

  std::shared_ptr<const MapContext> map_;
  std::shared_ptr<const Traversability> trav_;  // on map cells (components for connected())
  int f_ = 1;                                   // map cells per heuristic cell edge
  int w_ = 0, h_ = 0;                           // heuristic cells
  double res_ = 1.0;                            // [m] heuristic cell edge
  std::vector<std::uint8_t> own_pass_;          // block traversability when f_ > 1
  const std::uint8_t* pass_ = nullptr;          // traversable heuristic cells
  // Per heuristic cell, in one array (a settled cell's neighbours touch one cache line each):
  // the cost to the goal and the stamp, gen_ when this goal touched the cell (g valid) and
  // gen_ | kClosed once it is settled.
  struct Cell {
    float g = 0.0f;
    std::uint32_t stamp = 0;
  };
  static constexpr std::uint32_t kClosed = 0x80000000u;
  static constexpr std::uint32_t kGenMask = 0x7fffffffu;
  std::vector<Cell> cells_;
  std::uint32_t gen_ = 0;
  // The open list: a radix heap (Ahuja, Mehlhorn, Orlin and Tarjan, 1990) on the bits of the
  // non-negative float f. The octile guide is consistent (every step costs at least its
  // length), so the f popped never decreases, which the radix heap needs.
  class RadixQueue {
   public:
    void clear();
    bool empty() const { return size_ == 0; }
    void push(float f, std::int32_t idx);
    std::int32_t pop();  // an item of least f; not empty()

   private:
    struct Item {
      std::uint32_t key;  // bits of f
      std::int32_t idx;
    };
    static int bucket_of(std::uint32_t key, std::uint32_t last);
    static constexpr std::size_t kKeepItems = 4096;  // a bucket's storage kept when emptied
    std::vector<Item> buckets_[33];
    std::uint32_t last_ = 0;  // key of the last pop
    std::size_t size_ = 0;
  };
  RadixQueue open_;
  std::vector<float> penalty_;  // per heuristic cell; empty: no clearance cost
  bool charged_ = true;         // penalty_ charged (set_clearance_charged)
  bool charging_ = true;        // charged_ as of the last reset() and penalty_ not empty
  double end_zone_ = 0.0;       // [m]
  // The cells of the current query's end zones, whose penalty is 0 until the next reset(), with
  // the penalty they had.
  std::vector<std::pair<std::int32_t, float>> zoned_;
  void restore_zones();
  void clear_zone(Point2 centre);
  int start_i_ = 0, start_j_ = 0;
  std::size_t settled_ = 0;
  bool goal_valid_ = false;
};

}  // namespace ffrs
