/**
 * @file planner.hpp
 * @brief The ffrs planning entry point: hybrid A* search, CG smoothing (reference paper, eq. 1-13)
 *        and validation of every returned path. No exceptions escape for bad input; every
 *        failure is a PlanStatus with a reason.
 */
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "ffrs_core/collision_checker.hpp"
#include "ffrs_core/hybrid_astar.hpp"
#include "ffrs_core/robot.hpp"
#include "ffrs_core/smoother.hpp"
#include "ffrs_core/validation.hpp"

namespace ffrs {

/// @brief Outcome of a planning request.
enum class PlanStatus {
  kOk,
  kInvalidInput,  ///< non-finite pose, bad parameters
  kStartOutsideMap,
  kGoalOutsideMap,
  kStartInCollision,
  kGoalInCollision,
  kNoPath,       ///< search exhausted or the goal is provably unreachable
  kTimeout,      ///< time or expansion budget exhausted
  kInvalidPath,  ///< no candidate path passed validation (never returned as ok)
  kCancelled,    ///< the caller's cancel function asked to stop (pre-emption)
};
const char* to_string(PlanStatus s);

/// @brief Which path was returned after validation.
enum class PathSource { kNone, kSmoothed, kEarlierIterate, kUnsmoothed };
const char* to_string(PathSource s);

/// @brief Every parameter of the planner, with defaults for the FFRS robots.
struct PlannerParams {
  RobotModel robot{};
  SearchParams search{};
  SmootherParams smoother{};  ///< kappa_max / kappa_limit are derived from the robot
  bool smooth = true;
  double kappa_margin = 0.05;           ///< search curvature = (1 - margin) * kappa_max
  double smoother_kappa_margin = 0.02;  ///< smoother curvature term at (1 - m) * kappa_max
  double path_spacing = 0.5;            ///< [m] nominal spacing of output points (<= 1)
  double lead_length = 0.5;             ///< [m] straight lead-in and lead-out where they fit
  double collision_margin = 0.15;       ///< [m] footprint inflation during the search
  double validation_margin = 0.02;      ///< [m] footprint inflation during validation
  double max_heading_error = 0.1;       ///< [rad] end segments vs start/goal yaw
  /// When the search finds no path with `collision_margin` (or runs out of its share of the
  /// budget), retry once with a tight configuration: margin `tight_margin`, primitives of
  /// `tight_step`, one more curvature level, `tight_heading_bins` heading bins, search curvature
  /// (1 - tight_kappa_margin) * kappa_max and no lead segments.
  bool tight_retry = true;
  /// When the tight retry fails too, a last retry with margin `final_margin` (close to the
  /// validation margin; same primitives as the tight retry): for goals and passages that leave
  /// the robot only centimetres. Skipped when the tight retry's enclosure check (footprint
  /// eroded by `enclosure_erosion`) found the goal or start enclosed: a binned verdict, strong
  /// evidence but no proof (proofs: reachability_certificate.hpp).
  bool final_retry = true;
  double final_margin = 0.03;  ///< [m]
  /// Whether the retries charge the search's clearance cost. Off by default: a retry runs where
  /// the normal search failed, mostly at a passage that only a smaller margin passes, so its
  /// path grazes there whatever the cost (on public-congested 10 of the 18 paths from retries
  /// had a clearance of 0 with the cost as without it), while the cost multiplies the retry's
  /// expansions (public-congested query 43: 65,250 against 37,995; query 69: 231,000 against
  /// 158,000, over the 1.5 s budget). See docs/benchmarks.md.
  bool retry_clearance_cost = false;
  /// Graze repair of the normal search's path: where the footprint grown by `repair_margin`
  /// [m] meets an obstacle (more than `repair_end_zone` [m] of path from either end, where the
  /// query's own poses may stand close to one), the stretch from `repair_window` [m] before to
  /// `repair_window` after it is searched again with that margin (without the clearance cost:
  /// the margin keeps the distance, and the length bounds the search), and
  /// the new piece replaces it when it is at most `repair_extra` (a fraction) plus 1 m longer.
  /// Each repair search may run for `repair_time` times the time the request took so far, at
  /// least 5 ms and at most `repair_time_max` [s], within the normal search's share of the
  /// budget. The clearance cost prices
  /// distance over the whole path; this acts on the grazes that a path's minimum clearance
  /// counts, without charging the rest of the path for them. 0 margin: off.
  double repair_margin = 0.55;   ///< [m]
  double repair_window = 12.0;   ///< [m]
  double repair_end_zone = 5.0;  ///< [m]
  double repair_extra = 0.15;
  double repair_time = 0.5;
  double repair_time_max = 0.02;  ///< [s]
  /// The retries' enclosure checks use the footprint eroded by this much on every side [m], so
  /// that their one-pose-per-bin verdict "enclosed" does not miss centimetre passages.
  double enclosure_erosion = 0.05;
  /// Time shares of the searches: each search but the last may run for `normal_share` of the
  /// time left when it starts (the normal search for that share of the budget, a tight retry
  /// after a normal search that used all of its share for normal_share * (1 - normal_share),
  /// more after one that failed at once); the last one gets whatever is left (a passage blocked
  /// only by the margin would otherwise let the normal search flood the map until the whole
  /// budget is gone).
  double normal_share = 0.5;
  /// With the clearance cost on (search.clearance and clearance_weight > 0): after the normal
  /// search succeeds, search once more without the cost and keep that path when it costs less
  /// under the cost (length plus clearance cost, as the search charges it). The search with the
  /// cost is weighted and turns greedy on hard queries, so its path is not always the cheaper
  /// one: it can take a long detour that keeps no more distance. Skipped when the path's cost
  /// is within `clearance_compare_gain` of the obstacle-free Dubins distance (no path can be
  /// cheaper by more); the second search may run for `clearance_compare_time` times the first
  /// one's time, at least 5 ms and at most `clearance_compare_max` [s]. Also skipped when the
  /// first search expanded fewer than `clearance_compare_density` states per metre of its
  /// path's cost [1/m]: a search that found its way easily stays close to the best path under
  /// its cost (on public-congested 13 of the 15 paths the comparison kept came from searches of
  /// more than 50 expansions per metre, while half of all searches there expand fewer than 19).
  /// Off by default: it shortens paths at low clearance weights, at the price of the second
  /// search's time (docs/benchmarks.md).
  bool clearance_compare = false;
  double clearance_compare_density = 0.0;  ///< [1/m]
  double clearance_compare_gain = 0.02;
  double clearance_compare_time = 1.0;
  double clearance_compare_max = 1.0;  ///< [s]
  double tight_kappa_margin = 0.01;
  double tight_margin = 0.1;  ///< [m]
  double tight_step = 1.0;    ///< [m]
  /// Heading bins of both retries (0: those of the search). Finer bins than the search's 72
  /// help next to walls, where a 5 deg bin can go to a primitive that leads nowhere instead of
  /// the one that leads out: at 144, 4 of the 91 failures of a generated petrochem site were
  /// planned, none on five other sites, and public-congested's time p99 rose 2.6x (retries
  /// explore more states). Off by default.
  int tight_heading_bins = 0;
  /// Return a fallback (earlier iterate, unsmoothed path) when the smoothed path fails
  /// validation. Off only to reproduce the paper's "original" numbers: the smoothed path is then
  /// returned as is with status kInvalidPath.
  bool fallback = true;
};

/// @brief Checks the parameters; names the first bad one in `error`.
bool validate(const PlannerParams& params, std::string* error);

/// @brief Result of one request.
struct PlanResult {
  PlanStatus status = PlanStatus::kInvalidInput;
  std::string reason;  ///< why, for anything but kOk (and notes for kOk)
  Path path;           ///< validated path (ok), or the invalid candidate (kInvalidPath)
  Path raw_path;       ///< the sampled search path before smoothing
  PathSource source = PathSource::kNone;
  ValidationReport validation;
  SmootherStop smoother_stop = SmootherStop::kIterations;
  int smoother_iterations = 0;
  std::size_t expansions = 0;
  double search_ms = 0.0;
  double smooth_ms = 0.0;
  double total_ms = 0.0;
  double length = 0.0;  ///< [m]
  /// The path comes from the search without the clearance cost (clearance_compare).
  bool plain_search = false;
  int repairs = 0;  ///< stretches replaced by the graze repair (PlannerParams::repair_margin)
};

/// @brief Plans on one map. Reuses its buffers: one instance per thread; the MapContext may be
/// shared.
class Planner {
 public:
  Planner(std::shared_ptr<const MapContext> map, const PlannerParams& params);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Plans from `start` to `goal` (rear-axle poses, map frame).
  /// `time_budget` [s] > 0 replaces the configured search budget for this request.
  PlanResult plan(const Pose2D& start, const Pose2D& goal, const CancelFn& cancel = {},
                  double time_budget = 0.0);

  const PlannerParams& params() const { return params_; }
  /// The validation checker (exact footprint plus the validation margin).
  const CollisionChecker& validation_checker() const { return *validation_checker_; }

 private:
  PlanResult plan_impl(const Pose2D& start, const Pose2D& goal, const CancelFn& cancel,
                       double time_budget);
  /// stage 0: normal search, 1: tight retry, 2: final retry.
  SearchResult run_search(int stage, const Pose2D& start, const Pose2D& goal,
                          std::chrono::steady_clock::time_point deadline, const CancelFn& cancel,
                          std::vector<ArcSegment>* segments, bool clearance_cost = true);

  std::shared_ptr<const MapContext> map_;
  PlannerParams params_;
  std::string params_error_;
  std::shared_ptr<const CollisionChecker> search_checker_;
  std::shared_ptr<const CollisionChecker> validation_checker_;
  std::unique_ptr<HybridAStar> search_;
  std::shared_ptr<const CollisionChecker> tight_checker_;
  std::unique_ptr<HybridAStar> tight_search_;
  std::shared_ptr<const CollisionChecker> final_checker_;
  std::unique_ptr<HybridAStar> final_search_;
  std::shared_ptr<const CollisionChecker> repair_checker_;
  std::unique_ptr<HybridAStar> repair_search_;
  /// Graze repair (PlannerParams::repair_margin) of a chain from `start`; returns the number of
  /// stretches replaced.
  int repair_grazes(const Pose2D& start, std::vector<ArcSegment>* segments,
                    std::chrono::steady_clock::time_point t0,
                    std::chrono::steady_clock::time_point deadline, const CancelFn& cancel);
  std::unique_ptr<Smoother> smoother_;
};

}  // namespace ffrs
