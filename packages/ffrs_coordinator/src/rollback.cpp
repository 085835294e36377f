#include "rollback.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "ffrs_coordinator/geometry.hpp"
#include "ffrs_coordinator/hose.hpp"
#include "ffrs_core/path_metrics.hpp"

namespace ffrs::coordinator::detail {

namespace {

/// One rollback search from a start pose: the candidate goals at the water source (one per
/// heading index), the paths planned to them and the best laid hose so far.
class RollbackSearch {
 public:
  RollbackSearch(MissionContext& cx, Planner& planner, const ValidationParams& route_vp,
                 const Pose2D& stop_pose, const Path& prefix)
      : cx_(cx),
        planner_(planner),
        vchk_(planner.validation_checker()),
        route_vp_(route_vp),
        stop_pose_(stop_pose),
        prefix_(prefix),
        start_(prefix.empty() ? stop_pose : prefix.back()),
        nh_(cx.req.water_source_has_heading ? 1 : cx.cf.source_headings),
        rkappa_(cx.cf.hose_robot.kappa_max) {}

  /// Candidate goals, one per heading index i (the given heading, or i * 2 pi / N): the first
  /// free position, the exact one first, then rings within the source tolerance. False (with
  /// the rejection in `rb`) when there is none.
  bool find_goals() {
    const Point2 src = cx_.src;
    std::vector<Point2> positions = {src};
    for (double frac : {0.5, 0.95}) {
      const double rad = frac * cx_.cf.source_tolerance;
      if (rad <= 0) continue;
      const int m = frac < 0.75 ? 8 : 16;
      for (int i = 0; i < m; ++i)
        positions.push_back(
            {src.x + rad * std::cos(i * kTwoPi / m), src.y + rad * std::sin(i * kTwoPi / m)});
    }
    goal_at_.assign(static_cast<std::size_t>(nh_), std::nullopt);
    tried_.assign(static_cast<std::size_t>(nh_), 0);
    for (int i = 0; i < nh_; ++i) {
      const double h = heading_of(i);
      for (const Point2& q : positions) {
        if (cx_.grid->contains(q.x, q.y) && vchk_.pose_free(q.x, q.y, h)) {
          goal_at_[static_cast<std::size_t>(i)] = Pose2D{q.x, q.y, h};
          order_.push_back(i);
          break;
        }
      }
    }
    if (order_.empty()) {
      rb.rejection = Rejection::kWaterSourceUnreachable;
      rb.reason = "water source unreachable: no collision-free pose of the hose robot within " +
                  fmt(cx_.cf.source_tolerance) + " m of " + cx_.src_txt +
                  (cx_.req.water_source_has_heading ? " with the given heading" : "");
      return false;
    }
    // Available indices by angular distance from the bearing.
    const double bearing = std::atan2(src.y - start_.y, src.x - start_.x);
    std::stable_sort(order_.begin(), order_.end(),
                     [&](int a, int b) { return ang_dist(a, bearing) < ang_dist(b, bearing); });
    return true;
  }

  /// At most retry_source_plans candidates, nearest the bearing first, until one fits.
  void run_limited() {
    int n_eval = 0;
    for (int i : order_) {
      if (rb.ok || n_eval >= cx_.cf.retry_source_plans) break;
      evaluate(i, false);
      ++n_eval;
    }
  }

  /// Every candidate (the shortest hose is kept).
  void run_all() {
    for (int i : order_) evaluate(i, true);
  }

  /// Guided: the bearing, then the approach direction of that path (the free-heading optimum
  /// arrives without a final turn), then every other heading until one works, then a descent
  /// over neighbouring headings while it shortens the hose.
  void run_guided() {
    evaluate(order_.front(), false);
    if (!first_path_.empty()) {
      const std::vector<double> fs_at = arc_lengths(first_path_);
      const Pose2D from = pose_at(first_path_, fs_at, fs_at.back() - 3.0 / rkappa_);
      const double app = std::atan2(cx_.src.y - from.y, cx_.src.x - from.x);
      int near = -1;
      for (int i : order_)
        if (near < 0 || ang_dist(i, app) < ang_dist(near, app)) near = i;
      if (untried(near)) evaluate(near, false);
    }
    for (int i : order_) {
      if (rb.ok || cx_.cancelled() || cx_.over_budget()) break;
      // Paths that reach the source but whose hose does not fit: the turn-around at the
      // target decides that, hardly the heading at the source.
      if (hose_failures_ >= cx_.cf.max_hose_failures) break;
      if (untried(i)) evaluate(i, false);
    }
    int extra = 0;
    while (rb.ok && extra < cx_.cf.max_source_plans && !cx_.cancelled() && !cx_.over_budget()) {
      const int b = best_i_;
      for (int d : {-1, +1}) {
        const int i = ((b + d) % nh_ + nh_) % nh_;
        if (untried(i) && extra < cx_.cf.max_source_plans) {
          evaluate(i, true);
          ++extra;
        }
      }
      if (best_i_ == b) break;  // no neighbour is shorter
    }
  }

  /// After a search without a fitting rollback: the rejection (a turn-around that the hose
  /// cannot follow, no turn-around, an unreachable source or the time budget).
  void explain_failure(bool diagnose) {
    if (planned_ > 0) {
      rb.path = first_path_;  // for diagnosis: a rollback whose hose does not fit
      rb.hose_failed = true;
      rb.rejection = Rejection::kNoTurnAround;
      rb.reason = "no turn-around fits at the target: " + hose_fail_;
      return;
    }
    if (!diagnose) {
      rb.rejection = Rejection::kNoTurnAround;
      rb.reason = "no turn-around fits at the target: " + first_fail_;
      return;
    }
    // Nothing reached the source. Turning at the target or the source itself? Plan from a
    // pose that needs no turn-around: the stop pose turned by 180 deg, else the hose robot's
    // current pose (both on the blocked map).
    std::optional<Pose2D> witness;
    const Pose2D rev{start_.x, start_.y, normalize_angle(start_.yaw + kPi)};
    if (vchk_.pose_free(rev)) {
      witness = rev;
    } else if (vchk_.pose_free(cx_.req.hose_pose)) {
      witness = cx_.req.hose_pose;
    }
    if (witness && !cx_.over_budget() && !cx_.cancelled()) {
      PlanResult w = planner_.plan(*witness, *goal_at_[static_cast<std::size_t>(order_.front())],
                                   cx_.cancel, cx_.budget(cx_.cf.rollback_time_budget));
      ++cx_.tm.core_plans;
      if (w.status == PlanStatus::kOk) {
        rb.rejection = Rejection::kNoTurnAround;
        rb.reason =
            "no turn-around fits at the target: the hose robot cannot turn from its "
            "stop pose " +
            fmt_pose(start_) + " without reversing (" + first_fail_ + ")";
        return;
      }
    }
    const bool over = cx_.over_budget();
    rb.rejection = over ? Rejection::kTimeBudget : Rejection::kWaterSourceUnreachable;
    rb.reason = over ? cx_.budget_txt : "water source unreachable: " + first_fail_;
  }

  Rollback rb;  ///< the best rollback so far, or why there is none

 private:
  double heading_of(int i) const {
    return cx_.req.water_source_has_heading ? normalize_angle(cx_.req.water_source_yaw)
                                            : normalize_angle(i * kTwoPi / nh_);
  }
  double ang_dist(int i, double h) const { return std::abs(normalize_angle(heading_of(i) - h)); }
  bool untried(int i) const {
    return i >= 0 && goal_at_[static_cast<std::size_t>(i)] && !tried_[static_cast<std::size_t>(i)];
  }

  /// Plans to candidate i and keeps it when its laid hose is the shortest so far.
  void evaluate(int i, bool prune) {
    const MissionPlannerConfig& cf = cx_.cf;
    tried_[static_cast<std::size_t>(i)] = 1;
    const Pose2D g = *goal_at_[static_cast<std::size_t>(i)];
    if (cx_.cancelled()) return;
    if (cx_.over_budget()) {
      if (first_fail_.empty()) first_fail_ = "time budget exhausted";
      return;
    }
    // The obstacle-free Dubins length bounds the rollback from below (1 m for sampling), and
    // the hose covers the rollback but for at most max_drag of dragged track: a candidate
    // whose bound exceeds the best hose by more than that cannot lay a shorter hose.
    if (prune && rb.ok &&
        checker_dubins_length(start_, g, 1.0 / rkappa_) - cf.hose.max_drag > rb.hose.length + 1.0)
      return;
    // Once a rollback fits, a further candidate only improves it: a few times the time the
    // best one took is enough (hard candidates are rarely much shorter).
    // The exhaustive search (a reference) gives every candidate the full budget.
    const double per_plan =
        rb.ok && !cf.source_heading_exhaustive
            ? std::min(cf.rollback_time_budget,
                       std::max(cf.rollback_improve_min_budget, 4e-3 * best_ms_))
            : cf.rollback_time_budget;
    PlanResult r = planner_.plan(start_, g, cx_.cancel, cx_.budget(per_plan));
    ++cx_.tm.core_plans;
    if (r.status != PlanStatus::kOk) {
      if (first_fail_.empty() && r.status != PlanStatus::kCancelled)
        first_fail_ = "heading " + fmt(g.yaw * 180.0 / kPi) + " deg: " + plan_failure(r);
      return;
    }
    if (!prefix_.empty()) {  // turn-around to the via pose, then on to the source
      Path merged = prefix_;
      merged.insert(merged.end(), r.path.begin() + 1, r.path.end());
      const ValidationReport rep = validate_path(merged, stop_pose_, g, vchk_, route_vp_);
      if (!rep.ok) {
        if (first_fail_.empty()) first_fail_ = "via pose: merged rollback invalid: " + rep.reason;
        return;
      }
      r.path = std::move(merged);
    }
    ++planned_;
    if (first_path_.empty()) first_path_ = r.path;
    LaidHose h = lay_hose(cx_.req.target, cf.shooter_robot.footprint, r.path, *cx_.grid, cf.hose);
    if (!h.ok) {
      if (hose_fail_.empty()) hose_fail_ = h.reason;
      ++hose_failures_;
      return;
    }
    const double end_d = std::hypot(h.points.back().x - cx_.src.x, h.points.back().y - cx_.src.y);
    if (end_d > cf.source_tolerance + 1e-9) return;
    if (!rb.ok || h.length < rb.hose.length) {
      rb.ok = true;
      rb.path = std::move(r.path);
      rb.hose = std::move(h);
      rb.goal = g;
      best_i_ = i;
      best_ms_ = r.total_ms;
    }
  }

  MissionContext& cx_;
  Planner& planner_;
  const CollisionChecker& vchk_;
  const ValidationParams& route_vp_;
  const Pose2D stop_pose_;
  const Path& prefix_;
  const Pose2D start_;
  const int nh_;         ///< candidate headings
  const double rkappa_;  ///< [1/m] the hose robot's curvature limit
  std::vector<std::optional<Pose2D>> goal_at_;
  std::vector<int> order_;  ///< available indices by angular distance from the bearing
  std::vector<char> tried_;
  std::string first_fail_, hose_fail_;
  int planned_ = 0, best_i_ = -1, hose_failures_ = 0;
  double best_ms_ = 0.0;  ///< [ms] planning time of the best rollback
  Path first_path_;       ///< first path that reached the source, for its approach direction
};

}  // namespace

RollbackPlanner::RollbackPlanner(MissionContext& cx, Planner& rollback,
                                 const ValidationParams& route_vp)
    : cx_(cx), planner_(rollback), route_vp_(route_vp) {}

Rollback RollbackPlanner::search_from(const Pose2D& stop_pose, const Path& prefix, bool limit,
                                      bool diagnose) {
  RollbackSearch s(cx_, planner_, route_vp_, stop_pose, prefix);
  if (!s.find_goals()) return std::move(s.rb);
  if (limit) {
    s.run_limited();
  } else if (cx_.req.water_source_has_heading || cx_.cf.source_headings == 1 ||
             cx_.cf.source_heading_exhaustive) {
    s.run_all();
  } else {
    s.run_guided();
  }
  if (!s.rb.ok && !cx_.cancelled()) s.explain_failure(diagnose);
  return std::move(s.rb);
}

std::vector<Path> RollbackPlanner::find_vias(const Pose2D& from) {
  const MissionPlannerConfig& cf = cx_.cf;
  const GridMap& grid = *cx_.grid;
  std::vector<Path> legs;
  const Point2 c = coupling_point(cf.shooter_robot.footprint, cx_.req.target);
  const double back = normalize_angle(cx_.req.target.yaw + kPi);
  const double to_src = std::atan2(cx_.src.y - c.y, cx_.src.x - c.x);
  std::vector<double> thetas;
  for (double d : {0.0, 30.0, -30.0, 60.0, -60.0}) thetas.push_back(back + d * kPi / 180.0);
  std::stable_sort(thetas.begin(), thetas.end(), [&](double a, double b) {
    return std::abs(normalize_angle(a - to_src)) < std::abs(normalize_angle(b - to_src));
  });
  for (double th : thetas) {
    for (double dist : cf.via_distances) {  // the nearest reachable via pose per direction
      if (cx_.cancelled() || cx_.over_budget() ||
          static_cast<int>(legs.size()) >= cf.via_candidates)
        return legs;
      const Pose2D w{c.x + dist * std::cos(th), c.y + dist * std::sin(th), normalize_angle(th)};
      if (!grid.contains(w.x, w.y) || !planner_.validation_checker().pose_free(w)) continue;
      if (!line_free(grid, c, {w.x, w.y}, cf.hose.collision_step)) continue;
      PlanResult r = planner_.plan(from, w, cx_.cancel, cx_.budget(cf.via_time_budget));
      ++cx_.tm.core_plans;
      if (r.status != PlanStatus::kOk || r.path.size() < 2 || r.length > cf.hose.max_drag) continue;
      legs.push_back(std::move(r.path));
      break;
    }
  }
  return legs;
}

Rollback RollbackPlanner::plan(const Pose2D& stop_pose, bool retry, bool via) {
  if (!via) return search_from(stop_pose, Path{}, retry, !retry);
  Rollback rb;
  rb.rejection = Rejection::kNoTurnAround;
  const std::vector<Path> legs = find_vias(stop_pose);
  if (legs.empty()) {
    rb.reason = "no turn-around fits at the target: no via pose within " +
                fmt(cx_.cf.hose.max_drag) + " m of turn-around lets the hose leave the coupling";
    return rb;
  }
  for (const Path& leg : legs) {
    if (cx_.cancelled() || cx_.over_budget()) break;
    Rollback r = search_from(stop_pose, leg, false, false);
    if (r.ok || r.rejection != Rejection::kNoTurnAround) return r;
    rb = std::move(r);
  }
  return rb;
}

}  // namespace ffrs::coordinator::detail
