#include "ffrs_coordinator/mission_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <utility>

#include "ffrs_coordinator/geometry.hpp"
#include "fire_choice.hpp"
#include "hose_route.hpp"
#include "mission_context.hpp"
#include "rollback.hpp"

namespace ffrs::coordinator {

namespace detail {

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string fmt(double v, int precision) {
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

MissionContext::MissionContext(const MissionRequest& request, const MissionPlannerConfig& config,
                               const CancelFn& cancel_fn, MissionTimings* timings)
    : req(request),
      cf(config),
      cancel(cancel_fn),
      tm(*timings),
      t0(Clock::now()),
      src(request.water_source),
      src_txt("(" + fmt(request.water_source.x) + ", " + fmt(request.water_source.y) + ")"),
      budget_txt("mission planning exceeded its time budget of " + fmt(config.mission_time_budget) +
                 " s") {}

double MissionContext::remaining() const {
  return cf.mission_time_budget - std::chrono::duration<double>(Clock::now() - t0).count();
}

double MissionContext::budget(double per_plan) const {
  // Never beyond the mission's (a budget <= 0 would mean the planner's own).
  const double rem = std::max(remaining(), 1e-3);
  return per_plan > 0 ? std::min(per_plan, rem) : std::min(cf.planner.search.time_budget, rem);
}

}  // namespace detail

using detail::fmt;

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
    case Rejection::kNoShootingPose:
      return "no_shooting_pose";
    case Rejection::kHoseInHeatZone:
      return "hose_in_heat_zone";
    case Rejection::kNotBetter:
      return "not_better";
    case Rejection::kBlockedByHose:
      return "blocked_by_hose";
    case Rejection::kNoReplan:
      return "no_replan";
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
        c.rollback_improve_min_budget >= 0 && c.mission_time_budget > 0))
    return fail("time budgets must be >= 0 s (mission_time_budget > 0 s)");
  return true;
}

bool validate(const MissionRequest& req, std::string* reason) {
  auto fail = [reason](const std::string& why) {
    if (reason) *reason = "invalid request: " + why;
    return false;
  };
  if (!is_finite(req.shooter_pose) || !is_finite(req.hose_pose) || !is_finite(req.target))
    return fail("a pose is not finite");
  if (!std::isfinite(req.water_source.x) || !std::isfinite(req.water_source.y) ||
      (req.water_source_has_heading && !std::isfinite(req.water_source_yaw)))
    return fail("the water source is not finite");
  const double hose_length = hose_length_of(req);
  if (!(hose_length > 0 && std::isfinite(hose_length)))
    return fail("the hose length must be finite and > 0 m (0: " + fmt(kDefaultHoseLength) + " m)");
  if (!(req.gap_min > 0 && req.gap_max > req.gap_min && std::isfinite(req.gap_max)))
    return fail("the following gap limits must satisfy 0 < gap_min < gap_max (got " +
                fmt(req.gap_min) + ", " + fmt(req.gap_max) + " m)");
  if (!(req.shooter_speed > 0 && req.hose_speed > 0 && std::isfinite(req.shooter_speed) &&
        std::isfinite(req.hose_speed)))
    return fail("speeds must be finite and > 0 m/s");
  return true;
}

// ------------------------------------------------------------------------------------------

using detail::Failure;
using detail::HoseRoute;
using detail::MissionContext;
using detail::Rollback;
using detail::ShooterRoute;
using detail::Stop;

namespace {

/// Step 1: the request's own checks, then the water source against the map.
std::optional<Failure> check_request(const MissionContext& cx) {
  std::string why;
  if (!validate(cx.req, &why)) return Failure{Rejection::kInvalidRequest, why};
  const GridMap& grid = *cx.grid;
  if (!grid.contains(cx.src.x, cx.src.y))
    return Failure{Rejection::kWaterSourceUnreachable,
                   "water source unreachable: " + cx.src_txt + " lies outside the map"};
  if (grid.blocked(grid.cell_x(cx.src.x), grid.cell_y(cx.src.y)))
    return Failure{Rejection::kWaterSourceUnreachable,
                   "water source unreachable: " + cx.src_txt + " lies inside an obstacle"};
  return std::nullopt;
}

/// The stop candidates of step 3 and the ones tried.
struct StopSet {
  std::vector<Stop> stops;
  /// Stops to try: the smallest gap, then about the middle and the end of what fits (a wider
  /// gap leaves a different turn-around).
  std::vector<std::size_t> attempts;
  double g0 = 0.0;  ///< [m] first stop gap tried (gap_min + margin, or the band's middle)
};

/// Step 3: the stop gaps that keep the robots apart with the hose robot's footprint free.
std::optional<Failure> find_stops(const MissionContext& cx, const ShooterRoute& sr,
                                  const CollisionChecker& stop_checker, StopSet* out) {
  const MissionRequest& req = cx.req;
  const MissionPlannerConfig& cf = cx.cf;
  const double ls = sr.length;
  double g0 = req.gap_min + cf.gap_margin;
  if (g0 > req.gap_max) g0 = 0.5 * (req.gap_min + req.gap_max);
  out->g0 = g0;
  if (ls < req.gap_min)
    return Failure{Rejection::kNoRoomAtTarget,
                   "no room behind the shooter: its route of " + fmt(ls) +
                       " m is shorter than the minimum following gap of " + fmt(req.gap_min) +
                       " m"};
  const OrientedRect shooter_rect = footprint_rect(cf.shooter_robot.footprint, req.target);
  double best_sep = -1e9;
  int stop_blocked = 0;
  std::vector<Stop>& stops = out->stops;
  for (double g = g0; g <= req.gap_max + 1e-9; g += cf.gap_step) {
    if (ls - g < 0) break;
    const std::size_t k = index_at_or_before(sr.s_at, ls - g);
    const double gact = ls - sr.s_at[k];
    if (gact < req.gap_min - 1e-9 || gact > req.gap_max + 1e-9) continue;
    if (!stops.empty() && stops.back().k == k) continue;
    const double sep =
        rect_separation(shooter_rect, footprint_rect(cf.hose_robot.footprint, sr.path[k]));
    best_sep = std::max(best_sep, sep);
    if (sep < cf.robot_clearance) continue;
    if (!stop_checker.pose_free(sr.path[k])) {
      ++stop_blocked;
      continue;
    }
    stops.push_back({k, gact, sep});
  }
  if (stops.empty())
    return Failure{Rejection::kNoRoomAtTarget,
                   "no room behind the shooter at the target: no stop pose on its route with a "
                   "gap in [" +
                       fmt(req.gap_min) + ", " + fmt(req.gap_max) + "] m keeps the robots " +
                       fmt(cf.robot_clearance) + " m apart (best " + fmt(best_sep, 2) +
                       " m) with the hose robot's footprint free (" + std::to_string(stop_blocked) +
                       " blocked)"};
  out->attempts = {0};
  if (stops.size() > 2) out->attempts.push_back(stops.size() / 2);
  if (stops.size() > 1) out->attempts.push_back(stops.size() - 1);
  return std::nullopt;
}

/// True when two zone lists are the same, value for value.
bool same_zones(const std::vector<Zone>& a, const std::vector<Zone>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Zone &x = a[i], &y = b[i];
    if (x.kind != y.kind || x.center.x != y.center.x || x.center.y != y.center.y ||
        x.radius != y.radius || x.polygon.size() != y.polygon.size())
      return false;
    for (std::size_t k = 0; k < x.polygon.size(); ++k)
      if (x.polygon[k].x != y.polygon[k].x || x.polygon[k].y != y.polygon[k].y) return false;
  }
  return true;
}

/// Step 6: the accepted geometry's figures and the hose length.
std::optional<Failure> lay_out(const MissionContext& cx, const ShooterRoute& sr, const Stop& stop,
                               HoseRoute hr, Rollback rb, MissionPlan* out) {
  const MissionPlannerConfig& cf = cx.cf;
  const double hose_length = hose_length_of(cx.req);
  out->hose_route = std::move(hr.path);
  out->schedule = std::move(hr.schedule);
  out->rollback_route = std::move(rb.path);
  out->laid_hose = std::move(rb.hose);
  out->hose_stop = sr.path[stop.k];
  out->rollback_goal = rb.goal;
  out->stop_gap = stop.gap;
  out->stop_separation = stop.sep;
  out->join_route_s = sr.s_at[hr.kj];
  out->join_hose_s = hr.join_len;
  out->hose_route_length = path_length(out->hose_route);
  out->rollback_length = path_length(out->rollback_route);
  out->hose_laid = out->laid_hose.length;
  out->hose_used = out->hose_laid + 2.0 * cf.hose_end_slack;
  out->hose_spare = hose_length - out->hose_used;
  const Pose2D& end = out->laid_hose.points.back();
  out->hose_end_distance = std::hypot(end.x - cx.src.x, end.y - cx.src.y);
  out->approach_time = out->schedule.samples.back().t;
  out->rollback_time = out->rollback_length / cx.req.hose_speed;
  out->mission_time = out->approach_time + out->rollback_time;
  if (out->hose_used > hose_length + 1e-9)
    return Failure{Rejection::kHoseTooShort,
                   "hose too short by " + fmt(out->hose_used - hose_length) +
                       " m: the laid hose needs " + fmt(out->hose_used) + " m (" +
                       fmt(out->hose_laid) + " m laid + 2 x " + fmt(cf.hose_end_slack) +
                       " m slack), the hose is " + fmt(hose_length) + " m"};
  return std::nullopt;
}

}  // namespace

struct MissionPlanner::Impl {
  std::unique_ptr<Planner> shooter;
  std::unique_ptr<Planner> hose;
  ValidationParams route_vp;
  // Rollback map for the last target: the shooter's rectangle blocked.
  std::optional<Pose2D> blocked_target;
  std::vector<Zone> blocked_zones;  // the request's hose_zones, blocked as well
  std::shared_ptr<const MapContext> blocked_map;
  std::unique_ptr<Planner> rollback;
  std::unique_ptr<CollisionChecker> stop_checker;  // hose footprint + search margin, blocked map
  detail::FireState fire;                          // fire missions: the heat-zone planner

  std::optional<Failure> plan_shooter_route(MissionContext& cx, ShooterRoute* out);
  std::optional<Failure> block_shooter(MissionContext& cx);
  std::optional<Failure> try_stops(MissionContext& cx, const ShooterRoute& sr, const StopSet& stops,
                                   MissionPlan* out);
};

/// Step 2: the shooter's route to the target (exact heading).
std::optional<Failure> MissionPlanner::Impl::plan_shooter_route(MissionContext& cx,
                                                                ShooterRoute* out) {
  const auto ts = detail::Clock::now();
  PlanResult rs = shooter->plan(cx.req.shooter_pose, cx.req.target, cx.cancel,
                                cx.budget(cx.cf.route_time_budget));
  ++cx.tm.core_plans;
  cx.tm.shooter_ms = detail::ms_since(ts);
  if (rs.status == PlanStatus::kCancelled || cx.cancelled())
    return Failure{Rejection::kCancelled, "cancelled"};
  if (rs.status != PlanStatus::kOk)
    return Failure{Rejection::kShooterRouteInfeasible,
                   "shooter route infeasible: " + detail::plan_failure(rs)};
  out->path = std::move(rs.path);
  out->s_at = arc_lengths(out->path);
  out->length = out->s_at.back();
  return std::nullopt;
}

/// The map of the rollback: the shooter's rectangle blocked, cached per target pose.
std::optional<Failure> MissionPlanner::Impl::block_shooter(MissionContext& cx) {
  const MissionRequest& req = cx.req;
  const MissionPlannerConfig& cf = cx.cf;
  const auto tmap = detail::Clock::now();
  if (!blocked_target || blocked_target->x != req.target.x || blocked_target->y != req.target.y ||
      blocked_target->yaw != req.target.yaw || !same_zones(blocked_zones, req.hose_zones)) {
    blocked_target.reset();
    std::string err;
    std::optional<GridMap> g = block_rect(
        *cx.grid,
        footprint_rect(cf.shooter_robot.footprint, req.target, cf.shooter_block_inflation), &err);
    if (!g)
      return Failure{Rejection::kInvalidRequest, "cannot block the shooter in the map: " + err};
    if (!req.hose_zones.empty()) {
      g = with_zones(*g, req.hose_zones, &err);
      if (!g) return Failure{Rejection::kInvalidRequest, "hose keep-out zones: " + err};
    }
    blocked_zones = req.hose_zones;
    blocked_map = std::make_shared<const MapContext>(std::move(*g));
    PlannerParams pr = cf.planner;
    pr.robot = cf.hose_robot;
    rollback = std::make_unique<Planner>(blocked_map, pr);
    stop_checker = std::make_unique<CollisionChecker>(blocked_map, cf.hose_robot.footprint,
                                                      cf.planner.collision_margin);
    blocked_target = req.target;
  }
  cx.tm.map_ms = detail::ms_since(tmap);
  return std::nullopt;
}

/// Steps 4 to 6 for the stops in turn: the hose robot's route, the rollback and the laid hose.
/// The first stop whose rollback fits is kept; when the turn-around fails there, the other
/// stops (and via poses when paths reached the source but the hose could not follow them).
std::optional<Failure> MissionPlanner::Impl::try_stops(MissionContext& cx, const ShooterRoute& sr,
                                                       const StopSet& stops, MissionPlan* out) {
  detail::HoseRoutePlanner hose_routes(cx, *hose, route_vp, sr, stops.g0);
  detail::RollbackPlanner rollbacks(cx, *rollback, route_vp);
  const Failure cancelled{Rejection::kCancelled, "cancelled"};
  Failure last{Rejection::kNone, ""};
  bool turn_failed = false, extended = false;
  // (stop, through a via pose); extended when the turn-around fails at the first stop.
  std::vector<std::pair<std::size_t, bool>> tries = {{stops.attempts.front(), false}};
  auto extend = [&](bool via) {  // the other stops, once
    if (extended) return;
    extended = true;
    for (std::size_t i = 1; i < stops.attempts.size(); ++i)
      tries.push_back({stops.attempts[i], via});
  };
  for (std::size_t t = 0; t < tries.size(); ++t) {
    const Stop& stop = stops.stops[tries[t].first];
    const bool via = tries[t].second;
    if (cx.cancelled()) return cancelled;
    if (cx.over_budget()) return Failure{Rejection::kTimeBudget, cx.budget_txt};
    const auto th = detail::Clock::now();
    HoseRoute hr = hose_routes.plan(stop);
    cx.tm.hose_ms += detail::ms_since(th);
    if (cx.cancelled()) return cancelled;
    if (!hr.ok) {
      if (!turn_failed)
        last = {Rejection::kHoseRouteInfeasible, "hose robot route infeasible: " + hr.reason};
      out->notes.push_back("stop gap " + fmt(stop.gap) +
                           " m: hose robot route infeasible: " + hr.reason);
      extend(false);  // the junction rarely depends on the stop, but try the others
      continue;
    }
    const auto tr = detail::Clock::now();
    Rollback rb = rollbacks.plan(sr.path[stop.k], turn_failed && !via, via);
    cx.tm.rollback_ms += detail::ms_since(tr);
    if (cx.cancelled()) return cancelled;
    if (rb.ok) return lay_out(cx, sr, stop, std::move(hr), std::move(rb), out);
    out->notes.push_back("stop gap " + fmt(stop.gap) + " m" + (via ? " (via pose)" : "") + ": " +
                         rb.reason);
    if (!turn_failed) {  // report the first stop's diagnosis
      last = {rb.rejection, rb.reason};
      out->hose_route = hr.path;
      out->hose_stop = sr.path[stop.k];
      out->stop_gap = stop.gap;
      out->rollback_route = rb.path;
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
      extend(rb.hose_failed);
    }
  }
  return last;
}

MissionPlanner::MissionPlanner(std::shared_ptr<const MapContext> map,
                               const MissionPlannerConfig& config, std::vector<Zone> zones)
    : map_(map),
      obstacle_map_(std::move(map)),
      zones_(std::move(zones)),
      config_(config),
      impl_(std::make_unique<Impl>()) {
  if (!map_) {
    config_error_ = "no map";
    return;
  }
  if (!validate(config_, &config_error_)) return;
  if (!validate(config_.fire, &config_error_)) return;
  if (!zones_.empty()) {
    std::optional<GridMap> zoned = with_zones(obstacle_map_->grid, zones_, &config_error_);
    if (!zoned) {
      config_error_ = "zones: " + config_error_;
      return;
    }
    map_ = std::make_shared<const MapContext>(std::move(*zoned));
  }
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
  MissionPlan out;
  MissionContext cx(req, config_, cancel, &out.timing);
  out.mission_id = req.mission_id;
  auto finish = [&](std::optional<Failure> failure) {
    if (failure) {
      out.state = MissionState::kRejected;
      out.rejection = failure->rejection;
      out.reason = std::move(failure->reason);
    } else {
      out.state = MissionState::kPlanned;
      out.rejection = Rejection::kNone;
      out.reason.clear();
    }
    out.timing.total_ms = detail::ms_since(cx.t0);
    return out;
  };
  if (!config_error_.empty())
    return finish(Failure{Rejection::kInvalidRequest, "invalid configuration: " + config_error_});
  if (req.fire) return detail::plan_fire(*this, &impl_->fire, req, cancel);
  cx.grid = &map_->grid;
  if (auto f = check_request(cx)) return finish(f);  // 1. request
  ShooterRoute sr;
  if (auto f = impl_->plan_shooter_route(cx, &sr)) return finish(f);  // 2. shooter route
  out.shooter_route = sr.path;
  out.shooter_length = sr.length;
  if (sr.length / req.shooter_speed > req.approach_limit)
    return finish(Failure{Rejection::kNotBetter, "the shooter's route takes " +
                                                     fmt(sr.length / req.shooter_speed) +
                                                     " s, more than the approach limit of " +
                                                     fmt(req.approach_limit) + " s"});
  if (auto f = impl_->block_shooter(cx)) return finish(f);  // the rollback's map
  StopSet stops;
  if (auto f = find_stops(cx, sr, *impl_->stop_checker, &stops)) return finish(f);  // 3. gaps
  return finish(impl_->try_stops(cx, sr, stops, &out));  // 4. hose route, 5. rollback, 6. hose
}

}  // namespace ffrs::coordinator
