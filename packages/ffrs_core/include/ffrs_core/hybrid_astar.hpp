/**
 * @file hybrid_astar.hpp
 * @brief Forward-only hybrid-state A* (Dolgov, Thrun, Montemerlo, Diebel, 2010).
 *
 * Continuous (x, y, yaw) states are binned by cell and heading; a bin keeps its cheapest state.
 * Motion primitives are arcs of fixed length whose curvatures are fractions of the search
 * curvature, so they follow from the configured turning radius. The heuristic is
 * max(obstacle-aware 2-D grid distance, obstacle-free Dubins distance). Each popped state tries
 * an analytic Dubins expansion to the exact goal pose (how often depends on its distance to the
 * goal); a collision-free shot ends the search once no open state can lead to a cheaper path
 * (at once when the shot pays no clearance cost).
 *
 * Costs: arc length, steering penalties and the soft clearance cost (clearance_cost.hpp), the
 * latter also on analytic shots and on the Dubins shortcuts of the found chain, so that neither
 * undoes it (compare Nav2 Smac's analytic_expansion_max_cost).
 */
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ffrs_core/clearance_cost.hpp"
#include "ffrs_core/collision_checker.hpp"
#include "ffrs_core/dubins.hpp"
#include "ffrs_core/obstacle_heuristic.hpp"

namespace ffrs {

/// @brief Parameters of the search, with defaults for 1 m grids and 3 x 2 m robots.
struct SearchParams {
  double xy_resolution = 1.0;     ///< [m] edge of a state bin (>= the map resolution is typical)
  int heading_bins = 72;          ///< number of heading bins over 2 pi
  double step = 1.6;              ///< [m] arc length of a motion primitive
  int curvature_steps = 2;        ///< curvature levels per side: kappa * k / n, k = 1..n
  double curve_penalty = 0.05;    ///< extra cost per metre driven at full curvature, fraction
  double switch_penalty = 2.0;    ///< [m] cost of a full change of curvature between primitives
  double heuristic_weight = 1.1;  ///< >= 1: offsets the steering penalties, speeds the search
  /// Every `escalate_every` expansions without a solution the heuristic weight is multiplied by
  /// `escalate_factor` (up to `max_heuristic_weight`): hard queries turn greedy instead of
  /// flooding the map; easy ones are unaffected (0 = never).
  int escalate_every = 10000;
  double escalate_factor = 1.5;
  double max_heuristic_weight = 4.0;
  double analytic_every = 20.0;  ///< [m] a Dubins shot every ceil(h / analytic_every) pops
  /// [m] cell of the obstacle-aware 2-D heuristic: on finer maps it runs on blocks of
  /// floor(heuristic_cell / resolution) map cells per edge (see obstacle_heuristic.hpp); at most
  /// the map resolution keeps the map's own cells.
  double heuristic_cell = 1.0;
  int max_expansions = 500000;  ///< expansion budget
  double time_budget = 1.5;     ///< [s] wall-clock budget of one search
  /// Expansions after which the planner checks whether the goal is enclosed (0 = never).
  int enclosure_check_after = 2000;
  int enclosure_budget = 5000;  ///< bins the backward enclosure check may visit
  /// A second, larger enclosure check after this many expansions (0 = none) with
  /// `enclosure_recheck_budget` bins: a goal pocket too large for the first check is still
  /// found before the budget runs out, at a cost only hard queries pay.
  int enclosure_recheck_after = 0;
  int enclosure_recheck_budget = 20000;
  /// Expansions after which a goal-rooted search over the reversed primitives (same bins, same
  /// footprint) collects the bins from which the goal can be reached (0 = never). When it
  /// exhausts them within `backward_budget`, states outside them are dropped and the search ends
  /// with kNoPath once none is left, instead of flooding the map (a gap blocked only by the
  /// search margin). Bins keep one representative pose each, so the set is an approximation:
  /// the planner turns it off in its last search.
  int backward_after = 3000;
  /// Shorten the found path with collision-free Dubins shortcuts between its segment
  /// boundaries (at most `shortcut_checks` collision-checked candidates in all).
  bool shortcut = true;
  int shortcut_checks = 600;
  int shortcut_passes = 3;  ///< passes over the chain (each on the last's result)
  /// Radius of the first candidate of a pair, times the search radius (gentle arcs); then the
  /// search radius itself. 1 (or less): the search radius only.
  double shortcut_gentle_factor = 2.0;
  int backward_budget = 10000;  ///< bins the backward reachability search may settle
  /// Soft clearance (clearance_cost.hpp): the desired footprint clearance [m] (0: off). The
  /// cost starts `clearance_soft` [m] above it (so that a path with room keeps the desired
  /// clearance rather than settling just below it) and grows quadratically to
  /// `clearance_weight` times the length at zero clearance; it is charged on primitives, Dubins
  /// shots and shortcuts alike. Not charged within `clearance_end_zone` [m] of the start and goal
  /// positions (the query's own poses may stand close to an obstacle). A collision stays a
  /// collision: the hard margin is the checker's.
  double clearance = 1.0;
  double clearance_soft = 0.5;
  double clearance_weight = 1.0;
  /// A second, tight band (clearance_cost.hpp): below `clearance_tight` [m] (at most the
  /// desired clearance plus `clearance_soft`; 0: off) a further `clearance_tight_weight` times
  /// ((t - c) / t)^2 per metre, for the grazes that a path's minimum clearance counts.
  double clearance_tight = 0.0;
  double clearance_tight_weight = 0.0;
  double clearance_end_zone = 4.0;
  /// A collision-free shot that pays clearance cost is kept at the latest after as many
  /// further expansions as it took to find it, and at least this many (then the search stops
  /// looking for a cheaper path).
  int shot_patience = 500;
};

/// @brief Outcome of one search.
enum class SearchStatus { kOk, kNoPath, kTimeout, kExpansionLimit, kCancelled };

/// @brief Polled every 256 expansions; returning true abandons the search (pre-emption).
using CancelFn = std::function<bool()>;

/// @brief Result: the geometric path as constant-curvature segments from the start pose.
struct SearchResult {
  SearchStatus status = SearchStatus::kNoPath;
  std::string reason;
  std::vector<ArcSegment> segments;  ///< from the start pose to the goal pose
  double length = 0.0;               ///< [m]
  std::size_t expansions = 0;
  std::size_t heuristic_cells = 0;  ///< cells settled by the 2-D heuristic
  std::size_t backward_bins = 0;    ///< bins settled by the backward reachability search
  bool enclosure_proof = false;     ///< kNoPath from the enclosure check (binned, its model)
  int stage = 0;                    ///< set by the planner: 0 normal, 1 tight, 2 final retry
  int dubins_shots = 0;
};

/// @brief Reusable search object; keeps its buffers between queries (not thread-safe, use one
/// per thread).
class HybridAStar {
 public:
  /// @param checker  footprint checker used for primitives and shots (margin included)
  /// @param kappa    search curvature [1/m], typically a little below the robot's maximum
  /// @param check_step  spacing [m] of collision checks along primitives and shots
  /// @param heuristic  the 2-D heuristic; may be shared by searches that never run at once
  HybridAStar(std::shared_ptr<const MapContext> map,
              std::shared_ptr<const CollisionChecker> checker, const SearchParams& params,
              double kappa, double check_step, std::shared_ptr<ObstacleHeuristic> heuristic);
  ~HybridAStar();
  HybridAStar(const HybridAStar&) = delete;

  /// Makes the enclosure check use its own checker, curvature [1/m] and check spacing [m]
  /// (e.g. the exact footprint and the robot's maximum curvature, so that "enclosed" holds for
  /// every path the validation would accept, not only for the search's inflated footprint).
  void set_enclosure_model(std::shared_ptr<const CollisionChecker> checker, double kappa,
                           double check_step);
  HybridAStar& operator=(const HybridAStar&) = delete;

  /// Searches from `start` to the exact `goal`; both must already be collision-free.
  /// `clearance_cost` false: this search ignores the soft clearance cost (length alone, as with
  /// `clearance` 0), on its primitives, shots, shortcuts and 2-D heuristic. States and shots
  /// whose cost plus heuristic exceeds `cost_limit` [m] are dropped: the search ends with
  /// kNoPath once nothing within it is left, and no path it returns costs more. The 2-D
  /// heuristic can exceed the remaining cost (its grid distance by up to about 8 % plus a
  /// cell), so a path just within the limit can be dropped: callers allow for that.
  SearchResult search(const Pose2D& start, const Pose2D& goal,
                      std::chrono::steady_clock::time_point deadline, const CancelFn& cancel = {},
                      bool clearance_cost = true,
                      double cost_limit = std::numeric_limits<double>::infinity());

  /// [m] Cost of a segment chain from `from` under this search's cost: its length plus the
  /// clearance cost (clearance_cost.hpp, 0 within clearance_end_zone of `zone_a` and `zone_b`,
  /// the query's start and goal), charged as on the search's primitives.
  double chain_cost(const Pose2D& from, const std::vector<ArcSegment>& segments, Point2 zone_a,
                    Point2 zone_b);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// @brief Samples a segment chain at `n + 1` equally spaced arc-length stations (exact).
Path sample_segments(const Pose2D& start, const std::vector<ArcSegment>& segments, int n);

/// @brief Total length [m] of a segment chain.
double total_length(const std::vector<ArcSegment>& segments);

}  // namespace ffrs
