#include "ffrs_coordinator/fleet.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <sstream>
#include <utility>

#include "ffrs_coordinator/geometry.hpp"

namespace ffrs::coordinator {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt1(double v) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(1);
  os << v;
  return os.str();
}

/// Squared distance from p to the segment a-b, and the segment parameter u in [0, 1].
double seg_dist2(Point2 p, Point2 a, Point2 b, double* u_out) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double l2 = dx * dx + dy * dy;
  double u = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  const double qx = a.x + u * dx - p.x, qy = a.y + u * dy - p.y;
  if (u_out) *u_out = u;
  return qx * qx + qy * qy;
}

bool same_path(const Path& a, const Path& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].yaw != b[i].yaw) return false;
  return true;
}

/// Index of the first pose at or after arc length s (clamped).
std::size_t index_from(const Path& p, double s) {
  if (p.empty()) return 0;
  const std::vector<double> s_at = arc_lengths(p);
  return index_at_or_before(s_at, std::max(0.0, s));
}

/// First pose of `route` from `from` whose footprint is not free, or -1.
long first_blocked(const Path& route, std::size_t from, const CollisionChecker& checker) {
  for (std::size_t i = from; i < route.size(); ++i)
    if (!checker.pose_free(route[i])) return static_cast<long>(i);
  return -1;
}

std::string at_txt(const Pose2D& p) { return "(" + fmt1(p.x) + ", " + fmt1(p.y) + ")"; }

}  // namespace

bool validate(const FleetParams& p, std::string* error) {
  auto fail = [error](const char* why) {
    if (error) *error = why;
    return false;
  };
  if (!(p.hose_keepout >= 0 && p.hose_keepout <= 10))
    return fail("hose_keepout must be in [0, 10] m");
  if (!(p.parked_inflation >= 0 && p.parked_inflation <= 10))
    return fail("parked_inflation must be in [0, 10] m");
  if (!(p.deviation_limit > 0 && p.deviation_limit <= 100))
    return fail("deviation_limit must be in (0, 100] m");
  return true;
}

RouteProgress track_progress(const Path& route, const Pose2D& pose, double s_prev,
                             double window_limit) {
  RouteProgress out;
  if (route.empty()) {
    out.deviation = kInf;
    return out;
  }
  const std::vector<double> s_at = arc_lengths(route);
  out.length = s_at.back();
  if (route.size() == 1) {
    out.deviation = std::hypot(pose.x - route[0].x, pose.y - route[0].y);
    return out;
  }
  const Point2 p{pose.x, pose.y};
  auto search = [&](double lo, double hi, double* best_d2, double* best_s) {
    for (std::size_t i = 0; i + 1 < route.size(); ++i) {
      if (s_at[i + 1] < lo || s_at[i] > hi) continue;
      double u = 0;
      const double d2 =
          seg_dist2(p, {route[i].x, route[i].y}, {route[i + 1].x, route[i + 1].y}, &u);
      if (d2 < *best_d2) {
        *best_d2 = d2;
        *best_s = s_at[i] + u * (s_at[i + 1] - s_at[i]);
      }
    }
  };
  double d2 = kInf, s = 0;
  search(s_prev - 2.0, s_prev + 50.0, &d2, &s);
  if (!(std::sqrt(d2) <= window_limit)) search(-kInf, kInf, &d2, &s);
  out.s = s;
  out.deviation = std::sqrt(d2);
  return out;
}

std::optional<GridMap> with_fleet_obstacles(const GridMap& map, const FleetObstacles& obs,
                                            double hose_keepout, double parked_inflation,
                                            std::string* error) {
  std::vector<std::uint8_t> cells = map.cells();
  const double res = map.resolution();
  const double r = hose_keepout + 0.5 * std::sqrt(2.0) * res;
  for (const FleetObstacles::Hose& h : obs.hoses) {
    if (!h.points) continue;
    const Path& pts = *h.points;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Point2 a{pts[k].x, pts[k].y};
      const Point2 b = k + 1 < pts.size() ? Point2{pts[k + 1].x, pts[k + 1].y} : a;
      const int i0 = std::max(0, map.cell_x(std::min(a.x, b.x) - r));
      const int i1 = std::min(map.width() - 1, map.cell_x(std::max(a.x, b.x) + r));
      const int j0 = std::max(0, map.cell_y(std::min(a.y, b.y) - r));
      const int j1 = std::min(map.height() - 1, map.cell_y(std::max(a.y, b.y) + r));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          if (seg_dist2(map.cell_center(i, j), a, b, nullptr) <= r * r) cells[map.index(i, j)] = 1;
    }
  }
  for (const FleetObstacles::Parked& pk : obs.parked) {
    mark_rect(map, footprint_rect(pk.footprint, pk.pose, parked_inflation), &cells);
  }
  return GridMap::create(map.width(), map.height(), res, map.origin(), std::move(cells), error);
}

Validity check_mission(const ActiveMission& m, const PairSpec& pair,
                       std::shared_ptr<const MapContext> ctx, double s_shooter, double s_hose,
                       double s_rollback) {
  Validity v;
  const CollisionChecker shooter(ctx, pair.shooter_robot.footprint, 0.0);
  const CollisionChecker hose(ctx, pair.hose_robot.footprint, 0.0);
  auto blocked = [&](const char* what, const Path& route, long k) {
    v.valid = false;
    v.reason = std::string(what) + " blocked at " + at_txt(route[static_cast<std::size_t>(k)]);
    return v;
  };
  if (long k = first_blocked(m.shooter, index_from(m.shooter, s_shooter), shooter); k >= 0)
    return blocked("the shooter's route", m.shooter, k);
  if (long k = first_blocked(m.hose, index_from(m.hose, s_hose), hose); k >= 0)
    return blocked("the hose robot's route", m.hose, k);
  if (long k = first_blocked(m.rollback, index_from(m.rollback, s_rollback), hose); k >= 0)
    return blocked("the rollback", m.rollback, k);
  const GridMap& g = ctx->grid;
  for (std::size_t k = 0; k < m.laid_hose.size(); ++k) {
    const Pose2D& q = m.laid_hose[k];
    if (g.blocked(g.cell_x(q.x), g.cell_y(q.y)))
      return blocked("the laid hose", m.laid_hose, static_cast<long>(k));
  }
  return v;
}

std::vector<int> assign_pairs(const std::vector<std::vector<double>>& cost,
                              AssignObjective objective) {
  const std::size_t nf = cost.size();
  std::size_t np = 0;
  for (const auto& row : cost) np = std::max(np, row.size());
  std::vector<int> best(nf, -1);
  auto c = [&](std::size_t f, std::size_t p) {
    return p < cost[f].size() && std::isfinite(cost[f][p]) ? cost[f][p] : kInf;
  };
  if (nf <= 8 && np <= 8) {
    // Exhaustive: (assigned count desc, objective asc, sum asc).
    int best_n = -1;
    double best_obj = kInf, best_sum = kInf;
    std::vector<int> cur(nf, -1);
    std::vector<bool> used(np, false);
    std::function<void(std::size_t, int, double, double)> dfs = [&](std::size_t f, int n,
                                                                    double sum, double worst) {
      if (f == nf) {
        const double obj = objective == AssignObjective::kWorst ? worst : sum;
        if (n > best_n || (n == best_n && (obj < best_obj - 1e-9 ||
                                           (obj < best_obj + 1e-9 && sum < best_sum - 1e-9)))) {
          best_n = n;
          best_obj = obj;
          best_sum = sum;
          best = cur;
        }
        return;
      }
      for (std::size_t p = 0; p < np; ++p) {
        if (used[p] || !std::isfinite(c(f, p))) continue;
        used[p] = true;
        cur[f] = static_cast<int>(p);
        dfs(f + 1, n + 1, sum + c(f, p), std::max(worst, c(f, p)));
        used[p] = false;
        cur[f] = -1;
      }
      dfs(f + 1, n, sum, worst);
    };
    dfs(0, 0, 0.0, 0.0);
    return best;
  }
  // Greedy: the cheapest remaining (fire, pair) first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> all;
  for (std::size_t f = 0; f < nf; ++f)
    for (std::size_t p = 0; p < np; ++p)
      if (std::isfinite(c(f, p))) all.emplace_back(c(f, p), f, p);
  std::sort(all.begin(), all.end());
  std::vector<bool> used(np, false);
  for (const auto& [v, f, p] : all) {
    (void)v;
    if (best[f] >= 0 || used[p]) continue;
    best[f] = static_cast<int>(p);
    used[p] = true;
  }
  return best;
}

// ------------------------------------------------------------------------------------------

struct FleetPlanner::PairState {
  std::optional<ActiveMission> active;
  std::optional<ActiveMission> retained;  // a failed mission whose hose and shooter stay put
  std::string obstacle_error;             // the other pairs' obstacles could not be blocked
  Track shooter, hose;
  bool shooter_off = false, hose_off = false;    // left the route (reported once)
  std::unique_ptr<MissionPlanner> planner;       // map + zones + other pairs' obstacles
  std::unique_ptr<MissionPlanner> free_planner;  // map + zones only (diagnosis)
  bool dirty = true, free_dirty = true;
};

FleetPlanner::FleetPlanner(std::vector<PairSpec> pairs, MissionPlannerConfig base,
                           FleetParams params)
    : pairs_(std::move(pairs)), base_(std::move(base)), params_(params) {
  for (std::size_t i = 0; i < pairs_.size(); ++i) state_.push_back(std::make_unique<PairState>());
}

FleetPlanner::~FleetPlanner() = default;

int FleetPlanner::pair_index(const std::string& id) const {
  for (std::size_t i = 0; i < pairs_.size(); ++i)
    if (pairs_[i].id == id) return static_cast<int>(i);
  return -1;
}

void FleetPlanner::set_map(std::shared_ptr<const MapContext> map) {
  map_ = std::move(map);
  for (auto& s : state_) s->dirty = s->free_dirty = true;
}

bool FleetPlanner::set_zones(std::vector<Zone> zones, std::string* error) {
  if (map_ && !zones.empty() && !with_zones(map_->grid, zones, error)) return false;
  zones_ = std::move(zones);
  for (auto& s : state_) s->dirty = s->free_dirty = true;
  return true;
}

const FleetPlanner::Track& FleetPlanner::track(std::size_t pair, bool shooter) const {
  return shooter ? state_[pair]->shooter : state_[pair]->hose;
}

const std::optional<ActiveMission>& FleetPlanner::active(std::size_t pair) const {
  return state_[pair]->active;
}

void FleetPlanner::invalidate_others(std::size_t pair) {
  for (std::size_t i = 0; i < state_.size(); ++i)
    if (i != pair) state_[i]->dirty = true;
}

void FleetPlanner::set_active(std::size_t pair, ActiveMission m) {
  PairState& s = *state_[pair];
  s.active = std::move(m);
  s.retained.reset();
  s.shooter.progress = {};
  s.hose.progress = {};
  s.hose.on_rollback = false;
  s.shooter_off = s.hose_off = false;
  update_progress(pair);
  invalidate_others(pair);
}

void FleetPlanner::clear_active(std::size_t pair, bool keep_obstacles) {
  PairState& s = *state_[pair];
  if (keep_obstacles && s.active) s.retained = std::move(s.active);
  s.active.reset();
  invalidate_others(pair);
}

void FleetPlanner::update_progress(std::size_t pair) {
  PairState& s = *state_[pair];
  if (!s.active) return;
  if (s.shooter.pose)
    s.shooter.progress = track_progress(s.active->shooter, *s.shooter.pose, s.shooter.progress.s);
  if (s.hose.pose) {
    if (!s.hose.on_rollback) {
      s.hose.progress = track_progress(s.active->hose, *s.hose.pose, s.hose.progress.s);
      if (s.hose.progress.s >= s.hose.progress.length - 0.5 && !s.active->rollback.empty()) {
        const RouteProgress rb = track_progress(s.active->rollback, *s.hose.pose, 0.0);
        if (rb.s > 1.0 && rb.deviation < params_.deviation_limit) {
          s.hose.on_rollback = true;
          s.hose.progress = rb;
        }
      }
    } else {
      s.hose.progress = track_progress(s.active->rollback, *s.hose.pose, s.hose.progress.s);
    }
  }
}

bool FleetPlanner::set_pose(std::size_t pair, bool shooter, const Pose2D& pose) {
  PairState& s = *state_[pair];
  (shooter ? s.shooter : s.hose).pose = pose;
  if (!s.active) return false;
  update_progress(pair);
  const Track& t = shooter ? s.shooter : s.hose;
  bool& off = shooter ? s.shooter_off : s.hose_off;
  const bool now_off = t.progress.deviation > params_.deviation_limit;
  const bool newly = now_off && !off;
  off = now_off;
  return newly;
}

FleetObstacles FleetPlanner::obstacles_for(std::size_t pair) const {
  FleetObstacles o;
  for (std::size_t i = 0; i < pairs_.size(); ++i) {
    const PairState& other = *state_[i];
    if (i == pair || (!other.active && !other.retained)) continue;
    const ActiveMission& m = other.active ? *other.active : *other.retained;
    if (!m.laid_hose.empty()) o.hoses.push_back({pairs_[i].id, m.mission_id, &m.laid_hose});
    if (!m.shooter.empty())
      o.parked.push_back(
          {pairs_[i].id, m.mission_id, pairs_[i].shooter_robot.footprint, m.shooter.back()});
  }
  return o;
}

MissionPlanner& FleetPlanner::planner(std::size_t pair) {
  PairState& s = *state_[pair];
  if (s.dirty || !s.planner) {
    MissionPlannerConfig cf = base_;
    cf.shooter_robot = pairs_[pair].shooter_robot;
    cf.hose_robot = pairs_[pair].hose_robot;
    const FleetObstacles obs = obstacles_for(pair);
    std::shared_ptr<const MapContext> m = map_;
    s.obstacle_error.clear();
    if (map_ && !obs.empty()) {
      std::string err;
      if (auto g = with_fleet_obstacles(map_->grid, obs, params_.hose_keepout,
                                        params_.parked_inflation, &err))
        m = std::make_shared<const MapContext>(std::move(*g));
      else
        s.obstacle_error = err.empty() ? "unknown error" : err;  // plan() fails closed
    }
    s.planner = std::make_unique<MissionPlanner>(m, cf, zones_);
    s.dirty = false;
  }
  return *s.planner;
}

std::shared_ptr<const MapContext> FleetPlanner::blocked_map(std::size_t pair) {
  return planner(pair).map();
}

MissionPlan FleetPlanner::plan(std::size_t pair, const MissionRequest& request,
                               const CancelFn& cancel) {
  MissionPlanner& mp = planner(pair);
  if (!state_[pair]->obstacle_error.empty()) {  // never plan without the other pairs' hoses
    MissionPlan out;
    out.mission_id = request.mission_id;
    out.state = MissionState::kRejected;
    out.rejection = Rejection::kInvalidRequest;
    out.reason = "cannot block the other pairs' hoses and shooters in the map: " +
                 state_[pair]->obstacle_error;
    return out;
  }
  MissionPlan out = mp.plan(request, cancel);
  if (out.state == MissionState::kPlanned || out.rejection == Rejection::kCancelled ||
      out.rejection == Rejection::kInvalidRequest || out.rejection == Rejection::kTimeBudget)
    return out;
  const FleetObstacles obs = obstacles_for(pair);
  if (obs.empty() || !map_) return out;
  // Would it plan without the other pairs? Then they are in the way: name them.
  PairState& s = *state_[pair];
  if (s.free_dirty || !s.free_planner) {
    MissionPlannerConfig cf = base_;
    cf.shooter_robot = pairs_[pair].shooter_robot;
    cf.hose_robot = pairs_[pair].hose_robot;
    s.free_planner = std::make_unique<MissionPlanner>(map_, cf, zones_);
    s.free_dirty = false;
  }
  const MissionPlan free = s.free_planner->plan(request, cancel);
  if (free.state != MissionState::kPlanned) return out;
  ActiveMission probe;
  probe.shooter = free.shooter_route;
  probe.hose = free.hose_route;
  probe.rollback = free.rollback_route;
  probe.laid_hose = free.laid_hose.points;
  std::string who;
  for (const FleetObstacles::Hose& h : obs.hoses) {
    FleetObstacles one;
    one.hoses.push_back(h);
    for (const FleetObstacles::Parked& p : obs.parked)
      if (p.pair_id == h.pair_id) one.parked.push_back(p);
    std::string err;
    auto g = with_fleet_obstacles(s.free_planner->map()->grid, one, params_.hose_keepout,
                                  params_.parked_inflation, &err);
    if (!g) continue;
    const Validity v =
        check_mission(probe, pairs_[pair], std::make_shared<const MapContext>(std::move(*g)), 0, 0);
    if (!v.valid) {
      who = "pair " + h.pair_id + " (mission " + h.mission_id + "): " + v.reason;
      break;
    }
  }
  if (who.empty()) who = "another pair's laid hose or parked shooter";
  out.rejection = Rejection::kBlockedByHose;
  out.reason =
      "blocked by another pair: every plan found crosses the laid hose or the shooter "
      "of " +
      who + "; with them in the way: " + out.reason;
  return out;
}

FleetPlanner::Assignment FleetPlanner::assign(const std::vector<MissionRequest>& requests,
                                              const std::vector<std::size_t>& free_pairs,
                                              const CancelFn& cancel) {
  const std::size_t nr = requests.size(), np = free_pairs.size();
  Assignment a;
  a.pair_of.assign(nr, -1);
  a.plans.resize(nr);
  a.why.assign(nr, "");
  std::vector<std::vector<double>> cost(nr, std::vector<double>(np, kInf));
  std::vector<std::vector<MissionPlan>> plans(nr, std::vector<MissionPlan>(np));
  auto request_for = [&](std::size_t r, std::size_t pair, std::string* why) {
    MissionRequest rq = requests[r];
    const PairState& s = *state_[pair];
    if (!s.shooter.pose || !s.hose.pose) {
      *why = "no pose received yet for " +
             (!s.shooter.pose ? pairs_[pair].shooter_id : pairs_[pair].hose_id);
      return std::optional<MissionRequest>();
    }
    rq.shooter_pose = *s.shooter.pose;
    rq.hose_pose = *s.hose.pose;
    return std::optional<MissionRequest>(rq);
  };
  std::vector<std::vector<std::string>> fails(nr);
  for (std::size_t r = 0; r < nr; ++r) {
    for (std::size_t k = 0; k < np; ++k) {
      std::string why;
      auto rq = request_for(r, free_pairs[k], &why);
      if (!rq) {
        fails[r].push_back(pairs_[free_pairs[k]].id + ": " + why);
        continue;
      }
      plans[r][k] = plan(free_pairs[k], *rq, cancel);
      if (plans[r][k].state == MissionState::kPlanned)
        cost[r][k] = plans[r][k].mission_time;
      else
        fails[r].push_back(pairs_[free_pairs[k]].id + ": " + plans[r][k].reason);
      if (cancel && cancel()) break;
    }
  }
  std::vector<int> pick = assign_pairs(cost, params_.objective);
  // Commit in order of time until water flows, each with the hoses of those before.
  std::vector<std::size_t> order;
  for (std::size_t r = 0; r < nr; ++r)
    if (pick[r] >= 0) order.push_back(r);
  std::sort(order.begin(), order.end(),
            [&](std::size_t x, std::size_t y) { return cost[x][pick[x]] < cost[y][pick[y]]; });
  std::vector<bool> taken(np, false);
  auto commit = [&](std::size_t r, std::size_t k, MissionPlan p) {
    ActiveMission m;
    m.mission_id = requests[r].mission_id;
    m.request = requests[r];
    m.request.shooter_pose = *state_[free_pairs[k]]->shooter.pose;
    m.request.hose_pose = *state_[free_pairs[k]]->hose.pose;
    m.shooter = p.shooter_route;
    m.hose = p.hose_route;
    m.rollback = p.rollback_route;
    m.laid_hose = p.laid_hose.points;
    m.revision = 1;
    m.revision_reason = "first plan";
    m.time_to_water = p.mission_time;
    set_active(free_pairs[k], std::move(m));
    a.pair_of[r] = static_cast<int>(free_pairs[k]);
    a.plans[r] = std::move(p);
    taken[k] = true;
  };
  std::vector<bool> done(nr, false);
  for (std::size_t r : order) {
    // Candidates: the assigned pair, then the other untaken pairs by cost.
    std::vector<std::size_t> ks;
    ks.push_back(static_cast<std::size_t>(pick[r]));
    std::vector<std::size_t> rest;
    for (std::size_t k = 0; k < np; ++k)
      if (k != static_cast<std::size_t>(pick[r]) && std::isfinite(cost[r][k])) rest.push_back(k);
    std::sort(rest.begin(), rest.end(),
              [&](std::size_t x, std::size_t y) { return cost[r][x] < cost[r][y]; });
    ks.insert(ks.end(), rest.begin(), rest.end());
    for (std::size_t k : ks) {
      if (taken[k]) continue;
      const std::size_t pair = free_pairs[k];
      // The plan of the cost matrix stands when the batch's earlier hoses leave it valid.
      ActiveMission probe;
      probe.shooter = plans[r][k].shooter_route;
      probe.hose = plans[r][k].hose_route;
      probe.rollback = plans[r][k].rollback_route;
      probe.laid_hose = plans[r][k].laid_hose.points;
      const Validity v = check_mission(probe, pairs_[pair], blocked_map(pair), 0, 0);
      MissionPlan p = v.valid ? plans[r][k] : plan(pair, *request_for(r, pair, &a.why[r]), cancel);
      if (p.state == MissionState::kPlanned) {
        commit(r, k, std::move(p));
        done[r] = true;
        break;
      }
      fails[r].push_back(pairs_[pair].id + " after the assignment: " + p.reason);
      a.plans[r] = std::move(p);
    }
  }
  for (std::size_t r = 0; r < nr; ++r) {
    if (done[r]) continue;
    bool any = false;
    for (std::size_t k = 0; k < np; ++k) any = any || std::isfinite(cost[r][k]);
    std::string why;
    if (np == 0) {
      why = "no free pair: every pair has an active mission";
    } else if (!any) {
      why = "no free pair can plan it";
    } else {
      why = "no free pair left: the other fires took the pairs that can reach it (" +
            std::string(params_.objective == AssignObjective::kWorst ? "least worst"
                                                                     : "least total") +
            " time until water flows)";
    }
    for (const std::string& f : fails[r]) why += "; " + f;
    a.why[r] = why;
    // The status carries the best failure's figures.
    for (std::size_t k = 0; k < np && a.plans[r].reason.empty(); ++k) a.plans[r] = plans[r][k];
  }
  return a;
}

MissionRequest FleetPlanner::replan_request(std::size_t pair) const {
  const PairState& s = *state_[pair];
  MissionRequest rq = s.active->request;
  // From the robots' current poses; without a pose since the plan, from where they started.
  if (s.shooter.pose) rq.shooter_pose = *s.shooter.pose;
  if (s.hose.pose) rq.hose_pose = *s.hose.pose;
  return rq;
}

FleetPlanner::Replan FleetPlanner::replan(std::size_t pair, const std::string& reason,
                                          const CancelFn& cancel) {
  Replan r;
  r.pair = pair;
  PairState& s = *state_[pair];
  if (!s.active) return r;
  r.mission_id = s.active->mission_id;
  r.reason = reason;
  if (!s.active->has_request) {
    r.plan.state = MissionState::kRejected;
    r.plan.rejection = Rejection::kNoReplan;
    r.plan.reason = "no replan: the plan was restored from a state file without its request";
    return r;
  }
  if (s.hose.on_rollback) {
    r.plan.state = MissionState::kRejected;
    r.plan.rejection = Rejection::kNoReplan;
    r.plan.reason = "no replan: the hose robot " + pairs_[pair].hose_id +
                    " is laying the hose (on its rollback)";
    return r;
  }
  const MissionRequest rq = replan_request(pair);
  r.plan = plan(pair, rq, cancel);
  if (r.plan.state != MissionState::kPlanned) return r;
  const ActiveMission& old = *s.active;
  if (same_path(old.shooter, r.plan.shooter_route) && same_path(old.hose, r.plan.hose_route) &&
      same_path(old.rollback, r.plan.rollback_route) &&
      same_path(old.laid_hose, r.plan.laid_hose.points)) {
    r.unchanged = true;
    return r;
  }
  ActiveMission m;
  m.mission_id = old.mission_id;
  m.request = rq;
  m.shooter = r.plan.shooter_route;
  m.hose = r.plan.hose_route;
  m.rollback = r.plan.rollback_route;
  m.laid_hose = r.plan.laid_hose.points;
  m.revision = old.revision + 1;
  m.revision_reason = reason;
  m.time_to_water = r.plan.mission_time;
  set_active(pair, std::move(m));
  r.replanned = true;
  return r;
}

std::vector<FleetPlanner::Replan> FleetPlanner::recheck(const std::string& cause,
                                                        const CancelFn& cancel) {
  std::vector<Replan> out;
  std::vector<bool> failed(pairs_.size(), false);
  for (std::size_t round = 0; round < std::max<std::size_t>(1, pairs_.size()); ++round) {
    bool changed = false;
    for (std::size_t p = 0; p < pairs_.size(); ++p) {
      PairState& s = *state_[p];
      if (!s.active || failed[p] || !map_) continue;
      const bool rb = s.hose.on_rollback;
      const Validity v = check_mission(*s.active, pairs_[p], blocked_map(p), s.shooter.progress.s,
                                       rb ? kInf : s.hose.progress.s, rb ? s.hose.progress.s : 0.0);
      if (v.valid) continue;
      Replan r = replan(p, cause + ": " + v.reason, cancel);
      if (!r.replanned) failed[p] = true;  // kept as it is; not checked again in this call
      changed = changed || r.replanned;
      out.push_back(std::move(r));
    }
    if (!changed) break;
  }
  return out;
}

}  // namespace ffrs::coordinator
