#include "ffrs_coordinator/mission_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "ffrs_coordinator/geometry.hpp"
#include "ffrs_core/path_metrics.hpp"

namespace ffrs::coordinator {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string fmt(double v, int precision = 1) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(precision);
  os << v;
  return os.str();
}

std::string fmt_pose(const Pose2D& p) {
  return "(" + fmt(p.x) + ", " + fmt(p.y) + ", " + fmt(p.yaw * 180.0 / kPi) + " deg)";
}

std::string plan_failure(const PlanResult& r) {
  std::string s = to_string(r.status);
  if (!r.reason.empty()) s += ": " + r.reason;
  return s;
}

bool finite_pose(const Pose2D& p) { return is_finite(p); }

}  // namespace

const char* to_string(MissionState s) {
  switch (s) {
    case MissionState::kAccepted:
      return "accepted";
    case MissionState::kPlanning:
      return "planning";
    case MissionState::kPlanned:
      return "planned";
    case MissionState::kRejected:
      return "rejected";
    case MissionState::kSuperseded:
      return "superseded";
  }
  return "unknown";
}

const char* to_string(Rejection r) {
  switch (r) {
    case Rejection::kNone:
      return "none";
    case Rejection::kInvalidRequest:
      return "invalid_request";
    case Rejection::kShooterRouteInfeasible:
      return "shooter_route_infeasible";
    case Rejection::kNoRoomAtTarget:
      return "no_room_at_target";
    case Rejection::kHoseRouteInfeasible:
      return "hose_route_infeasible";
    case Rejection::kNoTurnAround:
      return "no_turn_around";
    case Rejection::kWaterSourceUnreachable:
      return "water_source_unreachable";
    case Rejection::kHoseTooShort:
      return "hose_too_short";
    case Rejection::kTimeBudget:
      return "time_budget";
    case Rejection::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

bool validate(const MissionPlannerConfig& c, std::string* error) {
  auto fail = [error](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  std::string e;
  if (!validate(c.shooter_robot, &e)) return fail("shooter_robot: " + e);
  if (!validate(c.hose_robot, &e)) return fail("hose_robot: " + e);
  PlannerParams p = c.planner;
  p.robot = c.shooter_robot;
  if (!validate(p, &e)) return fail("planner: " + e);
  if (!(c.hose.kappa_max > 0 && std::isfinite(c.hose.kappa_max)))
    return fail("hose.kappa_max must be finite and > 0 1/m");
  if (!(c.hose.kappa_margin >= 0 && c.hose.kappa_margin < 1))
    return fail("hose.kappa_margin must be in [0, 1)");
  if (!(c.hose.max_piece > 0 && c.hose.max_piece <= 1.5))
    return fail("hose.max_piece must be in (0, 1.5] m");
  if (!(c.hose.coupling_max_angle > 0 && c.hose.coupling_max_angle <= kPi))
    return fail("hose.coupling_max_angle must be in (0, pi] rad");
  if (!(c.hose.max_straight > 0 && std::isfinite(c.hose.max_straight)))
    return fail("hose.max_straight must be finite and > 0 m");
  if (!(c.hose.max_drag > 0 && std::isfinite(c.hose.max_drag)))
    return fail("hose.max_drag must be finite and > 0 m");
  if (!(c.hose.arc_margin >= 0 && c.hose.arc_margin < 1))
    return fail("hose.arc_margin must be in [0, 1)");
  if (!(c.hose.max_arc_turn >= 0 && c.hose.max_arc_turn <= kPi && c.hose.max_arc_turn_wide >= 0 &&
        c.hose.max_arc_turn_wide <= kPi))
    return fail("hose.max_arc_turn and max_arc_turn_wide must be in [0, pi] rad");
  if (!(c.hose.collision_step > 0 && c.hose.collision_step <= 0.5))
    return fail("hose.collision_step must be in (0, 0.5] m");
  if (!(c.hose_end_slack >= 0 && std::isfinite(c.hose_end_slack)))
    return fail("hose_end_slack must be finite and >= 0 m");
  if (!(c.source_tolerance >= 0 && std::isfinite(c.source_tolerance)))
    return fail("source_tolerance must be finite and >= 0 m");
  if (c.source_headings < 1 || c.source_headings > 360)
    return fail("source_headings must be in [1, 360]");
  if (c.max_source_plans < 0 || c.retry_source_plans < 0 || c.max_hose_failures < 1)
    return fail("max_source_plans, retry_source_plans must be >= 0, max_hose_failures >= 1");
  if (!(c.gap_margin >= 0 && std::isfinite(c.gap_margin))) return fail("gap_margin must be >= 0");
  if (!(c.gap_step > 0 && std::isfinite(c.gap_step))) return fail("gap_step must be > 0 m");
  if (!(c.robot_clearance >= 0 && c.schedule_clearance >= 0))
    return fail("robot_clearance and schedule_clearance must be >= 0 m");
  if (!(c.shooter_block_inflation >= 0 && std::isfinite(c.shooter_block_inflation)))
    return fail("shooter_block_inflation must be >= 0 m");
  if (c.join_offsets.empty()) return fail("join_offsets must not be empty");
  for (double o : c.join_offsets)
    if (!(o >= 0 && std::isfinite(o))) return fail("join_offsets must be finite and >= 0 m");
  for (double d : c.via_distances)
    if (!(d > 0 && std::isfinite(d))) return fail("via_distances must be finite and > 0 m");
  if (!(c.via_time_budget > 0)) return fail("via_time_budget must be > 0 s");
  if (c.via_candidates < 0) return fail("via_candidates must be >= 0");
  if (!(c.schedule_dt > 0 && c.schedule_dt <= 1.0)) return fail("schedule_dt must be in (0, 1] s");
  if (!(c.route_time_budget >= 0 && c.join_time_budget >= 0 && c.rollback_time_budget >= 0 &&
        c.mission_time_budget > 0))
    return fail("time budgets must be >= 0 s (mission_time_budget > 0 s)");
  return true;
}

// ------------------------------------------------------------------------------------------

struct MissionPlanner::Impl {
  std::unique_ptr<Planner> shooter;
  std::unique_ptr<Planner> hose;
  ValidationParams route_vp;
  // Rollback map for the last target: the shooter's rectangle blocked.
  std::optional<Pose2D> blocked_target;
  std::shared_ptr<const MapContext> blocked_map;
  std::unique_ptr<Planner> rollback;
  std::unique_ptr<CollisionChecker> stop_checker;  // hose footprint + search margin, blocked map
};

MissionPlanner::MissionPlanner(std::shared_ptr<const MapContext> map,
                               const MissionPlannerConfig& config)
    : map_(std::move(map)), config_(config), impl_(std::make_unique<Impl>()) {
  if (!map_) {
    config_error_ = "no map";
    return;
  }
  if (!validate(config_, &config_error_)) return;
  config_error_.clear();
  PlannerParams ps = config_.planner;
  ps.robot = config_.shooter_robot;
  impl_->shooter = std::make_unique<Planner>(map_, ps);
  PlannerParams ph = config_.planner;
  ph.robot = config_.hose_robot;
  impl_->hose = std::make_unique<Planner>(map_, ph);
  // The core planner's own validation limits (planner.cpp), applied to merged paths.
  impl_->route_vp.kappa_max = config_.hose_robot.kappa_max * (1.0 - 1e-3);
  impl_->route_vp.max_spacing = 1.0;
  impl_->route_vp.max_heading_error = config_.planner.max_heading_error;
}

MissionPlanner::~MissionPlanner() = default;

MissionPlan MissionPlanner::plan(const MissionRequest& req, const CancelFn& cancel) {
  const auto t0 = Clock::now();
  MissionPlan out;
  out.mission_id = req.mission_id;
  MissionTimings& tm = out.timing;
  auto reject = [&](Rejection r, const std::string& why) {
    out.state = MissionState::kRejected;
    out.rejection = r;
    out.reason = why;
    tm.total_ms = ms_since(t0);
    return out;
  };
  const MissionPlannerConfig& cf = config_;
  if (!config_error_.empty())
    return reject(Rejection::kInvalidRequest, "invalid configuration: " + config_error_);

  // ---- 1. request
  if (!finite_pose(req.shooter_pose) || !finite_pose(req.hose_pose) || !finite_pose(req.target))
    return reject(Rejection::kInvalidRequest, "invalid request: a pose is not finite");
  if (!std::isfinite(req.water_source.x) || !std::isfinite(req.water_source.y) ||
      (req.water_source_has_heading && !std::isfinite(req.water_source_yaw)))
    return reject(Rejection::kInvalidRequest, "invalid request: the water source is not finite");
  const double hose_length = req.hose_length == 0.0 ? kDefaultHoseLength : req.hose_length;
  if (!(hose_length > 0 && std::isfinite(hose_length)))
    return reject(Rejection::kInvalidRequest,
                  "invalid request: the hose length must be finite and > 0 m (0: " +
                      fmt(kDefaultHoseLength) + " m)");
  if (!(req.gap_min > 0 && req.gap_max > req.gap_min && std::isfinite(req.gap_max)))
    return reject(Rejection::kInvalidRequest,
                  "invalid request: the following gap limits must satisfy 0 < gap_min < gap_max "
                  "(got " +
                      fmt(req.gap_min) + ", " + fmt(req.gap_max) + " m)");
  if (!(req.shooter_speed > 0 && req.hose_speed > 0 && std::isfinite(req.shooter_speed) &&
        std::isfinite(req.hose_speed)))
    return reject(Rejection::kInvalidRequest, "invalid request: speeds must be finite and > 0 m/s");
  const GridMap& grid = map_->grid;
  const Point2 src = req.water_source;
  const std::string src_txt = "(" + fmt(src.x) + ", " + fmt(src.y) + ")";
  if (!grid.contains(src.x, src.y))
    return reject(Rejection::kWaterSourceUnreachable,
                  "water source unreachable: " + src_txt + " lies outside the map");
  if (grid.blocked(grid.cell_x(src.x), grid.cell_y(src.y)))
    return reject(Rejection::kWaterSourceUnreachable,
                  "water source unreachable: " + src_txt + " lies inside an obstacle");

  auto remaining = [&]() {
    return cf.mission_time_budget - std::chrono::duration<double>(Clock::now() - t0).count();
  };
  // Per-plan budget [s], never beyond the mission's (a budget <= 0 would mean the planner's own).
  auto budget = [&](double per_plan) {
    const double rem = std::max(remaining(), 1e-3);
    return per_plan > 0 ? std::min(per_plan, rem) : std::min(cf.planner.search.time_budget, rem);
  };
  auto cancelled = [&]() { return cancel && cancel(); };
  auto over_budget = [&]() { return remaining() <= 0; };
  const std::string budget_txt =
      "mission planning exceeded its time budget of " + fmt(cf.mission_time_budget) + " s";

  // ---- 2. shooter route
  auto ts = Clock::now();
  PlanResult rs =
      impl_->shooter->plan(req.shooter_pose, req.target, cancel, budget(cf.route_time_budget));
  ++tm.core_plans;
  tm.shooter_ms = ms_since(ts);
  if (rs.status == PlanStatus::kCancelled || cancelled())
    return reject(Rejection::kCancelled, "cancelled");
  if (rs.status != PlanStatus::kOk)
    return reject(Rejection::kShooterRouteInfeasible,
                  "shooter route infeasible: " + plan_failure(rs));
  const Path& route = rs.path;
  out.shooter_route = route;
  const std::vector<double> s_at = arc_lengths(route);
  const double ls = s_at.back();
  out.shooter_length = ls;

  // ---- blocked map for the rollback (cached per target pose)
  const Footprint& fs = cf.shooter_robot.footprint;
  const Footprint& fh = cf.hose_robot.footprint;
  auto tmap = Clock::now();
  if (!impl_->blocked_target || impl_->blocked_target->x != req.target.x ||
      impl_->blocked_target->y != req.target.y || impl_->blocked_target->yaw != req.target.yaw) {
    impl_->blocked_target.reset();
    std::string err;
    std::optional<GridMap> g =
        block_rect(grid, footprint_rect(fs, req.target, cf.shooter_block_inflation), &err);
    if (!g)
      return reject(Rejection::kInvalidRequest, "cannot block the shooter in the map: " + err);
    impl_->blocked_map = std::make_shared<const MapContext>(std::move(*g));
    PlannerParams pr = cf.planner;
    pr.robot = cf.hose_robot;
    impl_->rollback = std::make_unique<Planner>(impl_->blocked_map, pr);
    impl_->stop_checker =
        std::make_unique<CollisionChecker>(impl_->blocked_map, fh, cf.planner.collision_margin);
    impl_->blocked_target = req.target;
  }
  tm.map_ms = ms_since(tmap);

  // ---- 3. stop gap candidates
  struct Stop {
    std::size_t k;
    double gap;
    double sep;
  };
  std::vector<Stop> stops;
  double g0 = req.gap_min + cf.gap_margin;
  if (g0 > req.gap_max) g0 = 0.5 * (req.gap_min + req.gap_max);
  if (ls < req.gap_min)
    return reject(Rejection::kNoRoomAtTarget,
                  "no room behind the shooter: its route of " + fmt(ls) +
                      " m is shorter than the minimum following gap of " + fmt(req.gap_min) + " m");
  const OrientedRect shooter_rect = footprint_rect(fs, req.target);
  double best_sep = -1e9;
  int stop_blocked = 0;
  for (double g = g0; g <= req.gap_max + 1e-9; g += cf.gap_step) {
    if (ls - g < 0) break;
    const std::size_t k = index_at_or_before(s_at, ls - g);
    const double gact = ls - s_at[k];
    if (gact < req.gap_min - 1e-9 || gact > req.gap_max + 1e-9) continue;
    if (!stops.empty() && stops.back().k == k) continue;
    const double sep = rect_separation(shooter_rect, footprint_rect(fh, route[k]));
    best_sep = std::max(best_sep, sep);
    if (sep < cf.robot_clearance) continue;
    if (!impl_->stop_checker->pose_free(route[k])) {
      ++stop_blocked;
      continue;
    }
    stops.push_back({k, gact, sep});
  }
  if (stops.empty())
    return reject(Rejection::kNoRoomAtTarget,
                  "no room behind the shooter at the target: no stop pose on its route with a gap "
                  "in [" +
                      fmt(req.gap_min) + ", " + fmt(req.gap_max) + "] m keeps the robots " +
                      fmt(cf.robot_clearance) + " m apart (best " + fmt(best_sep, 2) +
                      " m) with "
                      "the hose robot's footprint free (" +
                      std::to_string(stop_blocked) + " blocked)");
  // Stops to try: the smallest gap, then about the middle and the end of what fits (a wider
  // gap leaves a different turn-around).
  std::vector<std::size_t> attempts = {0};
  if (stops.size() > 2) attempts.push_back(stops.size() / 2);
  if (stops.size() > 1) attempts.push_back(stops.size() - 1);

  // ---- 4. hose robot route for a stop (join plans cached per junction)
  std::map<std::size_t, PlanResult> join_cache;
  ScheduleParams sp;
  sp.dt = cf.schedule_dt;
  sp.gap_min = req.gap_min;
  sp.gap_max = req.gap_max;
  sp.shooter_speed = req.shooter_speed;
  sp.hose_speed = req.hose_speed;
  sp.join_gap_target = g0;
  sp.robot_clearance = cf.schedule_clearance;
  struct HoseRoute {
    bool ok = false;
    std::string reason;
    Path path;
    Schedule schedule;
    std::size_t kj = 0;
    double join_len = 0.0;
  };
  auto hose_route_for = [&](const Stop& stop) {
    HoseRoute hr;
    std::vector<std::string> why;
    std::size_t last_kj = static_cast<std::size_t>(-1);
    for (double off : cf.join_offsets) {
      std::size_t kj = index_at_or_before(s_at, off);
      if (s_at[kj] < off - 1e-9 && kj + 1 < route.size()) ++kj;
      if (kj >= stop.k || kj == last_kj) continue;
      last_kj = kj;
      if (cancelled()) break;
      if (over_budget()) {
        why.push_back("time budget exhausted");
        break;
      }
      auto it = join_cache.find(kj);
      if (it == join_cache.end()) {
        it = join_cache
                 .emplace(kj, impl_->hose->plan(req.hose_pose, route[kj], cancel,
                                                budget(cf.join_time_budget)))
                 .first;
        ++tm.core_plans;
      }
      const PlanResult& jr = it->second;
      const std::string at = "junction at s = " + fmt(s_at[kj]) + " m: ";
      if (jr.status != PlanStatus::kOk || jr.path.size() < 2) {
        why.push_back(at + (jr.status == PlanStatus::kOk ? std::string("hose robot already there")
                                                         : plan_failure(jr)));
        continue;
      }
      Path p = jr.path;
      p.back() = route[kj];
      p.back().yaw = route[kj].yaw;
      const double join_len = path_length(p);
      p.insert(p.end(), route.begin() + static_cast<std::ptrdiff_t>(kj) + 1,
               route.begin() + static_cast<std::ptrdiff_t>(stop.k) + 1);
      const ValidationReport rep = validate_path(
          p, req.hose_pose, route[stop.k], impl_->hose->validation_checker(), impl_->route_vp);
      if (!rep.ok) {
        why.push_back(at + "merged route invalid: " + rep.reason);
        continue;
      }
      Schedule sc = build_schedule(route, p, s_at[kj], join_len, fs, fh, sp);
      if (!sc.ok) {
        why.push_back(at + "schedule: " + sc.reason);
        continue;
      }
      hr.ok = true;
      hr.path = std::move(p);
      hr.schedule = std::move(sc);
      hr.kj = kj;
      hr.join_len = join_len;
      return hr;
    }
    std::string r;
    for (const std::string& w : why) r += (r.empty() ? "" : "; ") + w;
    hr.reason = r.empty() ? "no junction before the stop pose" : r;
    return hr;
  };

  // ---- 5. rollback for a stop
  struct Rollback {
    bool ok = false;
    Rejection rejection = Rejection::kNone;
    std::string reason;
    Path path;
    LaidHose hose;
    Pose2D goal{};
    bool hose_failed = false;  ///< paths reached the source, their hoses did not fit
  };
  const double rkappa = cf.hose_robot.kappa_max;
  // A via pose for the turn-around: W = coupling + D (cos t, sin t) heading t, with t within
  // 60 deg of straight back (towards the source first) and D in via_distances. A rollback that
  // passes W heading t lets the hose lie straight from the coupling to W and then along the
  // track. The turn-around stop -> W (core plan on the blocked map) must be at most max_drag
  // long. Returns up to via_candidates turn-arounds, one per direction.
  auto find_vias = [&](const Pose2D& from) {
    std::vector<Path> legs;
    Planner& planner = *impl_->rollback;
    const Point2 c = coupling_point(fs, req.target);
    const double back = normalize_angle(req.target.yaw + kPi);
    const double to_src = std::atan2(src.y - c.y, src.x - c.x);
    std::vector<double> thetas;
    for (double d : {0.0, 30.0, -30.0, 60.0, -60.0}) thetas.push_back(back + d * kPi / 180.0);
    std::stable_sort(thetas.begin(), thetas.end(), [&](double a, double b) {
      return std::abs(normalize_angle(a - to_src)) < std::abs(normalize_angle(b - to_src));
    });
    for (double th : thetas) {
      for (double dist : cf.via_distances) {  // the nearest reachable via pose per direction
        if (cancelled() || over_budget() || static_cast<int>(legs.size()) >= cf.via_candidates)
          return legs;
        const Pose2D w{c.x + dist * std::cos(th), c.y + dist * std::sin(th), normalize_angle(th)};
        if (!grid.contains(w.x, w.y) || !planner.validation_checker().pose_free(w)) continue;
        if (!line_free(grid, c, {w.x, w.y}, cf.hose.collision_step)) continue;
        PlanResult r = planner.plan(from, w, cancel, budget(cf.via_time_budget));
        ++tm.core_plans;
        if (r.status != PlanStatus::kOk || r.path.size() < 2 || r.length > cf.hose.max_drag)
          continue;
        legs.push_back(std::move(r.path));
        break;
      }
    }
    return legs;
  };

  // Rollback from `start` to the water source, the path prefixed by `prefix` (the turn-around
  // from the stop pose to a via pose, or empty). `limit`: plan only `retry_source_plans`
  // candidates; `diagnose`: tell a turn-around failure from an unreachable source.
  auto search_from = [&](const Pose2D& stop_pose, const Path& prefix, bool limit, bool diagnose) {
    Rollback rb;
    Planner& planner = *impl_->rollback;
    const CollisionChecker& vchk = planner.validation_checker();
    const Pose2D start = prefix.empty() ? stop_pose : prefix.back();
    // Candidate goals, one per heading index i (the given heading, or i * 2 pi / N): the first
    // free position, the exact one first, then rings within the source tolerance.
    const int nh = req.water_source_has_heading ? 1 : cf.source_headings;
    auto heading_of = [&](int i) {
      return req.water_source_has_heading ? normalize_angle(req.water_source_yaw)
                                          : normalize_angle(i * kTwoPi / nh);
    };
    std::vector<Point2> positions = {src};
    for (double frac : {0.5, 0.95}) {
      const double rad = frac * cf.source_tolerance;
      if (rad <= 0) continue;
      const int m = frac < 0.75 ? 8 : 16;
      for (int i = 0; i < m; ++i)
        positions.push_back(
            {src.x + rad * std::cos(i * kTwoPi / m), src.y + rad * std::sin(i * kTwoPi / m)});
    }
    std::vector<std::optional<Pose2D>> goal_at(static_cast<std::size_t>(nh));
    std::vector<int> order;  // available indices by angular distance from the bearing
    const double bearing = std::atan2(src.y - start.y, src.x - start.x);
    for (int i = 0; i < nh; ++i) {
      const double h = heading_of(i);
      for (const Point2& q : positions) {
        if (grid.contains(q.x, q.y) && vchk.pose_free(q.x, q.y, h)) {
          goal_at[static_cast<std::size_t>(i)] = Pose2D{q.x, q.y, h};
          order.push_back(i);
          break;
        }
      }
    }
    if (order.empty()) {
      rb.rejection = Rejection::kWaterSourceUnreachable;
      rb.reason = "water source unreachable: no collision-free pose of the hose robot within " +
                  fmt(cf.source_tolerance) + " m of " + src_txt +
                  (req.water_source_has_heading ? " with the given heading" : "");
      return rb;
    }
    auto ang_dist = [&](int i, double h) { return std::abs(normalize_angle(heading_of(i) - h)); };
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return ang_dist(a, bearing) < ang_dist(b, bearing); });
    std::string first_fail, hose_fail;
    int planned = 0, best_i = -1, hose_failures = 0;
    double best_ms = 0.0;  // planning time of the best rollback
    const double radius = 1.0 / rkappa;
    std::vector<char> tried(static_cast<std::size_t>(nh), 0);
    Path first_path;  // first path that reached the source, for its approach direction
    // Plans to candidate i and keeps it when its laid hose is the shortest so far.
    auto evaluate = [&](int i, bool prune) {
      tried[static_cast<std::size_t>(i)] = 1;
      const Pose2D g = *goal_at[static_cast<std::size_t>(i)];
      if (cancelled()) return;
      if (over_budget()) {
        if (first_fail.empty()) first_fail = "time budget exhausted";
        return;
      }
      // The obstacle-free Dubins length bounds the rollback from below (1 m for sampling), and
      // the hose covers the rollback but for at most max_drag of dragged track: a candidate
      // whose bound exceeds the best hose by more than that cannot lay a shorter hose.
      if (prune && rb.ok &&
          checker_dubins_length(start, g, radius) - cf.hose.max_drag > rb.hose.length + 1.0)
        return;
      // Once a rollback fits, a further candidate only improves it: a few times the time the
      // best one took is enough (hard candidates are rarely much shorter).
      // The exhaustive search (a reference) gives every candidate the full budget.
      const double per_plan =
          rb.ok && !cf.source_heading_exhaustive
              ? std::min(cf.rollback_time_budget, std::max(0.05, 4e-3 * best_ms))
              : cf.rollback_time_budget;
      PlanResult r = planner.plan(start, g, cancel, budget(per_plan));
      ++tm.core_plans;
      if (r.status != PlanStatus::kOk) {
        if (first_fail.empty() && r.status != PlanStatus::kCancelled)
          first_fail = "heading " + fmt(g.yaw * 180.0 / kPi) + " deg: " + plan_failure(r);
        return;
      }
      if (!prefix.empty()) {  // turn-around to the via pose, then on to the source
        Path merged = prefix;
        merged.insert(merged.end(), r.path.begin() + 1, r.path.end());
        const ValidationReport rep = validate_path(merged, stop_pose, g, vchk, impl_->route_vp);
        if (!rep.ok) {
          if (first_fail.empty()) first_fail = "via pose: merged rollback invalid: " + rep.reason;
          return;
        }
        r.path = std::move(merged);
      }
      ++planned;
      if (first_path.empty()) first_path = r.path;
      LaidHose h = lay_hose(req.target, fs, r.path, grid, cf.hose);
      if (!h.ok) {
        if (hose_fail.empty()) hose_fail = h.reason;
        ++hose_failures;
        return;
      }
      const double end_d = std::hypot(h.points.back().x - src.x, h.points.back().y - src.y);
      if (end_d > cf.source_tolerance + 1e-9) return;
      if (!rb.ok || h.length < rb.hose.length) {
        rb.ok = true;
        rb.path = std::move(r.path);
        rb.hose = std::move(h);
        rb.goal = g;
        best_i = i;
        best_ms = r.total_ms;
      }
    };
    auto untried = [&](int i) {
      return i >= 0 && goal_at[static_cast<std::size_t>(i)] && !tried[static_cast<std::size_t>(i)];
    };
    if (limit) {
      int n_eval = 0;
      for (int i : order) {
        if (rb.ok || n_eval >= cf.retry_source_plans) break;
        evaluate(i, false);
        ++n_eval;
      }
    } else if (nh == 1 || cf.source_heading_exhaustive) {
      for (int i : order) evaluate(i, true);
    } else {
      // Guided: the bearing, then the approach direction of that path (the free-heading
      // optimum arrives without a final turn), then every other heading until one works, then
      // a descent over neighbouring headings while it shortens the hose.
      evaluate(order.front(), false);
      if (!first_path.empty()) {
        const std::vector<double> fs_at = arc_lengths(first_path);
        const Pose2D from = pose_at(first_path, fs_at, fs_at.back() - 3.0 / rkappa);
        const double app = std::atan2(src.y - from.y, src.x - from.x);
        int near = -1;
        for (int i : order)
          if (near < 0 || ang_dist(i, app) < ang_dist(near, app)) near = i;
        if (untried(near)) evaluate(near, false);
      }
      for (int i : order) {
        if (rb.ok || cancelled() || over_budget()) break;
        // Paths that reach the source but whose hose does not fit: the turn-around at the
        // target decides that, hardly the heading at the source.
        if (hose_failures >= cf.max_hose_failures) break;
        if (untried(i)) evaluate(i, false);
      }
      int extra = 0;
      while (rb.ok && extra < cf.max_source_plans && !cancelled() && !over_budget()) {
        const int b = best_i;
        for (int d : {-1, +1}) {
          const int i = ((b + d) % nh + nh) % nh;
          if (untried(i) && extra < cf.max_source_plans) {
            evaluate(i, true);
            ++extra;
          }
        }
        if (best_i == b) break;  // no neighbour is shorter
      }
    }
    if (rb.ok || cancelled()) return rb;
    if (planned > 0) {
      rb.path = first_path;  // for diagnosis: a rollback whose hose does not fit
      rb.hose_failed = true;
      rb.rejection = Rejection::kNoTurnAround;
      rb.reason = "no turn-around fits at the target: " + hose_fail;
      return rb;
    }
    // Nothing reached the source. Turning at the target or the source itself? Plan from a
    // pose that needs no turn-around: the stop pose turned by 180 deg, else the hose robot's
    // current pose (both on the blocked map).
    std::optional<Pose2D> witness;
    const Pose2D rev{start.x, start.y, normalize_angle(start.yaw + kPi)};
    if (vchk.pose_free(rev)) {
      witness = rev;
    } else if (vchk.pose_free(req.hose_pose)) {
      witness = req.hose_pose;
    }
    if (!diagnose) {
      rb.rejection = Rejection::kNoTurnAround;
      rb.reason = "no turn-around fits at the target: " + first_fail;
      return rb;
    }
    if (witness && !over_budget() && !cancelled()) {
      PlanResult w = planner.plan(*witness, *goal_at[static_cast<std::size_t>(order.front())],
                                  cancel, budget(cf.rollback_time_budget));
      ++tm.core_plans;
      if (w.status == PlanStatus::kOk) {
        rb.rejection = Rejection::kNoTurnAround;
        rb.reason =
            "no turn-around fits at the target: the hose robot cannot turn from its "
            "stop pose " +
            fmt_pose(start) + " without reversing (" + first_fail + ")";
        return rb;
      }
    }
    rb.rejection = over_budget() ? Rejection::kTimeBudget : Rejection::kWaterSourceUnreachable;
    rb.reason = over_budget() ? budget_txt : "water source unreachable: " + first_fail;
    return rb;
  };

  // `retry`: a later stop after a failed turn-around (few candidates, no diagnosis). `via`:
  // turn round through a via pose first (see find_vias), trying each reachable one in turn.
  auto rollback_for = [&](const Stop& stop, bool retry, bool via) {
    const Pose2D stop_pose = route[stop.k];
    if (!via) return search_from(stop_pose, Path{}, retry, !retry);
    Rollback rb;
    rb.rejection = Rejection::kNoTurnAround;
    const std::vector<Path> legs = find_vias(stop_pose);
    if (legs.empty()) {
      rb.reason = "no turn-around fits at the target: no via pose within " + fmt(cf.hose.max_drag) +
                  " m of turn-around lets the hose leave the coupling";
      return rb;
    }
    for (const Path& leg : legs) {
      if (cancelled() || over_budget()) break;
      Rollback r = search_from(stop_pose, leg, false, false);
      if (r.ok || r.rejection != Rejection::kNoTurnAround) return r;
      rb = std::move(r);
    }
    return rb;
  };

  // ---- try the stops
  Rejection last_rej = Rejection::kNone;
  std::string last_reason;
  bool turn_failed = false, extended = false;
  // (stop, through a via pose); extended when the turn-around fails at the first stop.
  std::vector<std::pair<std::size_t, bool>> tries = {{attempts.front(), false}};
  for (std::size_t t = 0; t < tries.size(); ++t) {
    const Stop& stop = stops[tries[t].first];
    const bool via = tries[t].second;
    if (cancelled()) return reject(Rejection::kCancelled, "cancelled");
    if (over_budget()) return reject(Rejection::kTimeBudget, budget_txt);
    auto th = Clock::now();
    HoseRoute hr = hose_route_for(stop);
    tm.hose_ms += ms_since(th);
    if (cancelled()) return reject(Rejection::kCancelled, "cancelled");
    if (!hr.ok) {
      if (!turn_failed) {
        last_rej = Rejection::kHoseRouteInfeasible;
        last_reason = "hose robot route infeasible: " + hr.reason;
      }
      out.notes.push_back("stop gap " + fmt(stop.gap) +
                          " m: hose robot route infeasible: " + hr.reason);
      if (!extended) {  // the junction rarely depends on the stop, but try the others
        extended = true;
        for (std::size_t i = 1; i < attempts.size(); ++i) tries.push_back({attempts[i], false});
      }
      continue;
    }
    auto tr = Clock::now();
    Rollback rb = rollback_for(stop, turn_failed && !via, via);
    tm.rollback_ms += ms_since(tr);
    if (cancelled()) return reject(Rejection::kCancelled, "cancelled");
    if (!rb.ok) {
      out.notes.push_back("stop gap " + fmt(stop.gap) + " m" + (via ? " (via pose)" : "") + ": " +
                          rb.reason);
      if (!turn_failed) {  // report the first stop's diagnosis
        last_rej = rb.rejection;
        last_reason = rb.reason;
        out.hose_route = hr.path;
        out.hose_stop = route[stop.k];
        out.stop_gap = stop.gap;
        out.rollback_route = rb.path;
      }
      if (rb.rejection != Rejection::kNoTurnAround) break;
      if (!turn_failed) {
        // Another stop may turn; when paths reached the source but the hose could not follow
        // their turn-around, turn round through a via pose (same stop first).
        turn_failed = true;
        if (rb.hose_failed) {
          for (std::size_t i = t + 1; i < tries.size(); ++i) tries[i].second = true;
          tries.insert(tries.begin() + static_cast<std::ptrdiff_t>(t) + 1, {tries[t].first, true});
        }
        if (!extended) {
          extended = true;
          for (std::size_t i = 1; i < attempts.size(); ++i)
            tries.push_back({attempts[i], rb.hose_failed});
        }
      }
      continue;
    }
    // ---- 6. accepted geometry: figures and the hose length
    out.hose_route = std::move(hr.path);
    out.schedule = std::move(hr.schedule);
    out.rollback_route = std::move(rb.path);
    out.laid_hose = std::move(rb.hose);
    out.hose_stop = route[stop.k];
    out.rollback_goal = rb.goal;
    out.stop_gap = stop.gap;
    out.stop_separation = stop.sep;
    out.join_route_s = s_at[hr.kj];
    out.join_hose_s = hr.join_len;
    out.hose_route_length = path_length(out.hose_route);
    out.rollback_length = path_length(out.rollback_route);
    out.hose_laid = out.laid_hose.length;
    out.hose_used = out.hose_laid + 2.0 * cf.hose_end_slack;
    out.hose_spare = hose_length - out.hose_used;
    out.hose_end_distance =
        std::hypot(out.laid_hose.points.back().x - src.x, out.laid_hose.points.back().y - src.y);
    out.approach_time = out.schedule.samples.back().t;
    out.rollback_time = out.rollback_length / req.hose_speed;
    out.mission_time = out.approach_time + out.rollback_time;
    if (out.hose_used > hose_length + 1e-9) {
      return reject(Rejection::kHoseTooShort,
                    "hose too short by " + fmt(out.hose_used - hose_length) +
                        " m: the laid hose "
                        "needs " +
                        fmt(out.hose_used) + " m (" + fmt(out.hose_laid) + " m laid + 2 x " +
                        fmt(cf.hose_end_slack) + " m slack), the hose is " + fmt(hose_length) +
                        " m");
    }
    out.state = MissionState::kPlanned;
    out.rejection = Rejection::kNone;
    out.reason.clear();
    tm.total_ms = ms_since(t0);
    return out;
  }
  return reject(last_rej, last_reason);
}

}  // namespace ffrs::coordinator
