#include "fire_choice.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <sstream>
#include <utility>

#include "ffrs_coordinator/geometry.hpp"
#include "ffrs_coordinator/mission_planner.hpp"
#include "ffrs_core/collision_checker.hpp"
#include "ffrs_core/dubins.hpp"

namespace ffrs::coordinator::detail {

FireState::FireState() = default;
FireState::~FireState() = default;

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

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

/// [m] distance from p to the rectangle (0 inside).
double rect_distance(const OrientedRect& r, Point2 p) {
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  const double dx = p.x - r.center.x, dy = p.y - r.center.y;
  const double u = std::abs(c * dx + s * dy) - r.half_length;
  const double v = std::abs(-s * dx + c * dy) - r.half_width;
  return std::hypot(std::max(u, 0.0), std::max(v, 0.0));
}

/// Octile shortest-path distances [m] from the cell of `from` over the cells whose obstacle
/// distance is at least `clearance` and whose centre lies outside the disc (`keep_out`,
/// `keep_out_r`); +inf where unreachable.
std::vector<float> geodesic(const MapContext& map, Point2 from, double clearance,
                            Point2 keep_out = {}, double keep_out_r = 0.0) {
  const GridMap& g = map.grid;
  const int w = g.width(), h = g.height();
  std::vector<float> d(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
  const int si = g.cell_x(from.x), sj = g.cell_y(from.y);
  if (!g.in_bounds(si, sj)) return d;
  // The cells that may be entered, decided once per cell.
  std::vector<std::uint8_t> pass(static_cast<std::size_t>(w) * h, 0);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      if (g.blocked(i, j) || map.distance.distance(i, j) < clearance) continue;
      if (keep_out_r > 0) {
        const Point2 c = g.cell_center(i, j);
        if (std::hypot(c.x - keep_out.x, c.y - keep_out.y) < keep_out_r) continue;
      }
      pass[g.index(i, j)] = 1;
    }
  auto ok = [&](int i, int j) { return g.in_bounds(i, j) && pass[g.index(i, j)] != 0; };
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  d[g.index(si, sj)] = 0.0f;
  open.push({0.0f, static_cast<int>(g.index(si, sj))});
  const float res = static_cast<float>(g.resolution());
  const float diag = res * static_cast<float>(std::sqrt(2.0));
  while (!open.empty()) {
    const auto [dist, idx] = open.top();
    open.pop();
    if (dist > d[static_cast<std::size_t>(idx)]) continue;
    const int i = idx % w, j = idx / w;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (!di && !dj) continue;
        const int ni = i + di, nj = j + dj;
        if (!ok(ni, nj)) continue;
        if (di && dj && (!ok(i + di, j) || !ok(i, j + dj))) continue;  // no corner cutting
        const float nd = dist + (di && dj ? diag : res);
        const std::size_t n = g.index(ni, nj);
        if (nd < d[n]) {
          d[n] = nd;
          open.push({nd, static_cast<int>(n)});
        }
      }
  }
  return d;
}

/// The smallest geodesic value in the 3 x 3 cells around p (the rear axle may sit in a cell
/// that the clearance excludes while its neighbour is in); +inf if none.
double geodesic_at(const GridMap& g, const std::vector<float>& d, Point2 p) {
  const int ci = g.cell_x(p.x), cj = g.cell_y(p.y);
  double best = std::numeric_limits<double>::infinity();
  for (int j = cj - 1; j <= cj + 1; ++j)
    for (int i = ci - 1; i <= ci + 1; ++i)
      if (g.in_bounds(i, j)) best = std::min(best, static_cast<double>(d[g.index(i, j)]));
  return best;
}

/// True when every cell the segment a-b passes through is free (Amanatides and Woo's grid
/// traversal; a segment through a cell corner visits both side cells).
bool segment_cells_free(const GridMap& g, Point2 a, Point2 b) {
  const double r = g.resolution();
  const double ax = (a.x - g.origin().x) / r, ay = (a.y - g.origin().y) / r;
  const double bx = (b.x - g.origin().x) / r, by = (b.y - g.origin().y) / r;
  int i = static_cast<int>(std::floor(ax)), j = static_cast<int>(std::floor(ay));
  const int bi = static_cast<int>(std::floor(bx)), bj = static_cast<int>(std::floor(by));
  const double dx = bx - ax, dy = by - ay;
  const int si = dx > 0 ? 1 : -1, sj = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double tdx = dx != 0 ? std::abs(1.0 / dx) : inf, tdy = dy != 0 ? std::abs(1.0 / dy) : inf;
  double tx = dx != 0 ? ((si > 0 ? std::floor(ax) + 1 - ax : ax - std::floor(ax)) * tdx) : inf;
  double ty = dy != 0 ? ((sj > 0 ? std::floor(ay) + 1 - ay : ay - std::floor(ay)) * tdy) : inf;
  const int steps = std::abs(bi - i) + std::abs(bj - j);
  if (g.blocked(i, j)) return false;
  for (int k = 0; k < steps; ++k) {
    if (std::abs(tx - ty) < 1e-12) {  // through a corner: both neighbours, then the diagonal
      if (g.blocked(i + si, j) || g.blocked(i, j + sj)) return false;
      i += si, j += sj, tx += tdx, ty += tdy;
      ++k;
    } else if (tx < ty) {
      i += si, tx += tdx;
    } else {
      j += sj, ty += tdy;
    }
    if (g.blocked(i, j)) return false;
  }
  return true;
}

/// [m] Length of the shortest forward path of turning radius `r` from pose `p` to the point
/// `t`, end heading free: an arc on the turning circle of either side, then the tangent line
/// (the shortest such path when `t` lies outside that circle); +inf when `t` lies inside both.
double arc_line_to_point(const Pose2D& p, Point2 t, double r) {
  double best = std::numeric_limits<double>::infinity();
  for (const double side : {1.0, -1.0}) {  // left (counter-clockwise), right
    const double cx = p.x - side * r * std::sin(p.yaw), cy = p.y + side * r * std::cos(p.yaw);
    const double dx = t.x - cx, dy = t.y - cy, d2 = dx * dx + dy * dy;
    if (d2 < r * r) continue;
    const double line = std::sqrt(d2 - r * r);
    const double from = std::atan2(p.y - cy, p.x - cx);
    const double to = std::atan2(dy, dx) - side * std::atan2(line, r);  // tangent point
    double arc = side * (to - from);
    arc -= 2.0 * kPi * std::floor(arc / (2.0 * kPi));
    best = std::min(best, r * arc + line);
  }
  return best;
}

/**
 * [m] Estimated shortest laid hose from the coupling to the water source, obstacles ignored:
 * the hose leaves the coupling within `max_angle` of straight back (`back_yaw`) and bends no
 * tighter than radius `r` (hose.hpp), so it is at least the shortest forward path of that
 * radius from the coupling, over start headings sampled every 15 deg of that range, to the
 * source: an arc and its tangent, and within 3 r of the source also two arcs (Dubins paths
 * over end headings sampled every 15 deg). With the source a few metres ahead of the shooter
 * the hose has to loop round.
 */
double hose_curve(Point2 coupling, double back_yaw, double max_angle, Point2 source, double r) {
  const int n = std::max(1, static_cast<int>(std::ceil(2.0 * max_angle / (kPi / 12))));
  // Beyond 3 r an arc and its tangent are the shortest path to a point (the end heading free).
  const bool near = std::hypot(source.x - coupling.x, source.y - coupling.y) < 3.0 * r;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= n; ++k) {
    const Pose2D p{coupling.x, coupling.y, back_yaw - max_angle + 2.0 * max_angle * k / n};
    best = std::min(best, arc_line_to_point(p, source, r));
    if (near)  // two arcs can be shorter there: Dubins paths over sampled end headings
      for (int e = 0; e < 24; ++e)
        best = std::min(best, dubins_distance(p, {source.x, source.y, 2.0 * kPi * e / 24}, r));
  }
  return best;
}

bool same_fire(const Fire& a, const Fire& b) {
  return a.center.x == b.center.x && a.center.y == b.center.y && a.radius == b.radius &&
         a.heat_release_rate == b.heat_release_rate;
}

}  // namespace

MissionPlan plan_fire(const MissionPlanner& outer, FireState* state, const MissionRequest& request,
                      const CancelFn& cancel) {
  const auto t0 = Clock::now();
  const MissionPlannerConfig& cf = outer.config();
  const FireParams& fp = cf.fire;
  MissionPlan out;
  out.mission_id = request.mission_id;
  auto reject = [&](Rejection why, std::string reason) {
    out.state = MissionState::kRejected;
    out.rejection = why;
    out.reason = std::move(reason);
    out.timing.total_ms = ms_since(t0);
    return out;
  };
  const Fire fire = *request.fire;
  std::string why;
  if (!validate(fire, &why)) return reject(Rejection::kInvalidRequest, "invalid request: " + why);
  {
    MissionRequest check = request;
    check.fire.reset();
    check.target = request.shooter_pose;  // the target is chosen
    if (!validate(check, &why)) return reject(Rejection::kInvalidRequest, why);
  }
  const GridMap& grid = outer.map()->grid;
  const GridMap& obstacles = outer.obstacle_map()->grid;
  if (!grid.contains(fire.center.x, fire.center.y))
    return reject(Rejection::kInvalidRequest, "invalid request: the fire at (" +
                                                  fmt(fire.center.x) + ", " + fmt(fire.center.y) +
                                                  ") lies outside the map");

  FireReport rep;
  rep.fire = fire;
  rep.heat_release_rate = heat_release_rate(fire, fp);
  rep.robot_zone_radius = heat_zone_radius(fire, fp, fp.robot_heat_limit);
  rep.hose_zone_radius = heat_zone_radius(fire, fp, fp.hose_heat_limit);
  rep.wind_applies = fire.wind_speed >= fp.wind_min_speed && fire.wind_speed > 0;
  rep.counts.assign(static_cast<std::size_t>(CandidateVerdict::kWorse) + 1, 0);

  // The robots must not stand in the heat zone already (they could not start).
  const Footprint& sf = cf.shooter_robot.footprint;
  const Footprint& hf = cf.hose_robot.footprint;
  for (const auto& [name, pose, foot] :
       {std::tuple<const char*, Pose2D, Footprint>{"water-shooting", request.shooter_pose, sf},
        std::tuple<const char*, Pose2D, Footprint>{"hose-extension", request.hose_pose, hf}}) {
    const double dn = rect_distance(footprint_rect(foot, pose), fire.center);
    if (dn < rep.robot_zone_radius) {
      out.fire = rep;
      return reject(Rejection::kNoShootingPose, std::string("no shooting pose: the ") + name +
                                                    " robot stands in the heat zone (" +
                                                    fmt(radiant_flux(fire, fp, dn)) + " kW/m^2 > " +
                                                    fmt(fp.robot_heat_limit) + " kW/m^2 within " +
                                                    fmt(rep.robot_zone_radius) + " m of the fire)");
    }
  }

  // The planner on the map with the robots' heat zone blocked (cached per fire).
  const auto tmap = Clock::now();
  const double q_fire = rep.heat_release_rate;
  if (!state->inner || !state->fire || !same_fire(*state->fire, fire) ||
      state->heat_release_rate != q_fire) {
    state->inner.reset();
    Zone heat;
    heat.id = "fire heat (robots)";
    heat.center = fire.center;
    heat.radius = rep.robot_zone_radius;
    std::optional<GridMap> zoned = with_zones(grid, {heat}, &why);
    if (!zoned) return reject(Rejection::kInvalidRequest, "cannot block the heat zone: " + why);
    MissionPlannerConfig inner_cf = cf;
    inner_cf.mission_time_budget = fp.candidate_time_budget;
    state->inner = std::make_unique<MissionPlanner>(
        std::make_shared<const MapContext>(std::move(*zoned)), inner_cf);
    if (!state->inner->config_error().empty()) {
      const std::string e = state->inner->config_error();
      state->inner.reset();
      return reject(Rejection::kInvalidRequest, "invalid configuration: " + e);
    }
    state->fire = fire;
    state->heat_release_rate = q_fire;
  }
  MissionPlanner& inner = *state->inner;
  const MapContext& zmap = *inner.map();

  // Lower bounds of the route lengths: octile geodesics over cells the rear axle can occupy.
  const double clearance = std::max(0.0, 0.5 * std::min(sf.width, hf.width) - grid.resolution());
  const std::vector<float> from_shooter =
      geodesic(zmap, {request.shooter_pose.x, request.shooter_pose.y}, clearance);
  // The rollback keeps the hose robot (and so the hose) out of the hose's heat zone.
  const std::vector<float> from_source = geodesic(zmap, request.water_source, clearance,
                                                  fire.center, rep.hose_zone_radius + clearance);
  out.timing.map_ms = ms_since(tmap);
  constexpr double kOctile = 1.0824;  // octile paths exceed straight ones by at most this
  const double hose_length = hose_length_of(request);

  // Candidates and their static rules.
  const CollisionChecker checker(inner.map(), sf, cf.planner.collision_margin);
  std::vector<FireCandidate>& cands = rep.candidates;
  std::vector<double> rest;     // [s] per candidate: the part of its bound beyond the approach
  std::vector<double> penalty;  // [s] per candidate: its heat and wind terms of the objective
  const int n_bearings = std::max(1, static_cast<int>(std::round(2.0 * kPi / fp.bearing_step)));
  const double wind_x = std::cos(fire.wind_direction), wind_y = std::sin(fire.wind_direction);
  for (double ring = fp.range_min; ring <= fp.range_max + 1e-9; ring += fp.ring_step) {
    for (int k = 0; k < n_bearings; ++k) {
      const double phi = 2.0 * kPi * k / n_bearings;
      const Point2 cannon{fire.center.x + (fire.radius + ring) * std::cos(phi),
                          fire.center.y + (fire.radius + ring) * std::sin(phi)};
      for (double off : fp.heading_offsets) {
        FireCandidate c;
        const double yaw = wrap(phi + kPi + off);
        c.pose = {cannon.x - fp.cannon_offset * std::cos(yaw),
                  cannon.y - fp.cannon_offset * std::sin(yaw), yaw};
        const OrientedRect rect = footprint_rect(sf, c.pose);
        const double near = rect_distance(rect, fire.center);
        c.edge_distance =
            std::hypot(cannon.x - fire.center.x, cannon.y - fire.center.y) - fire.radius;
        c.flux = radiant_flux(fire, fp, near);
        double rest_of = 0.0;
        // The tie-breakers: heat, and closeness to the downwind side.
        double penalty_of = fp.heat_weight * c.flux / fp.robot_heat_limit;
        if (rep.wind_applies) {
          const double ux = cannon.x - fire.center.x, uy = cannon.y - fire.center.y;
          const double n = std::hypot(ux, uy);
          if (n > 0) penalty_of += fp.wind_weight * 0.5 * (1.0 + (ux * wind_x + uy * wind_y) / n);
        }
        auto verdict = [&]() {
          for (const Point2& p : corners(rect))
            if (!obstacles.contains(p.x, p.y)) return CandidateVerdict::kOutsideMap;
          if (!obstacles.contains(cannon.x, cannon.y)) return CandidateVerdict::kOutsideMap;
          if (c.edge_distance < fp.range_min - 1e-9 || c.edge_distance > fp.range_max + 1e-9)
            return CandidateVerdict::kOutOfRange;
          const double bearing = std::atan2(fire.center.y - cannon.y, fire.center.x - cannon.x);
          if (std::abs(wrap(bearing - yaw)) > fp.yaw_range + 1e-9) return CandidateVerdict::kAim;
          if (c.flux > fp.robot_heat_limit) return CandidateVerdict::kHeat;
          {  // the hose's coupling, the centre of the shooter's rear edge
            const Point2 coupling{c.pose.x - sf.rear_overhang * std::cos(yaw),
                                  c.pose.y - sf.rear_overhang * std::sin(yaw)};
            if (std::hypot(coupling.x - fire.center.x, coupling.y - fire.center.y) <
                rep.hose_zone_radius)
              return CandidateVerdict::kHeat;
          }
          if (rep.wind_applies) {
            const double ux = (cannon.x - fire.center.x), uy = (cannon.y - fire.center.y);
            const double n = std::hypot(ux, uy);
            if (n > 0 && std::acos(std::clamp((ux * wind_x + uy * wind_y) / n, -1.0, 1.0)) <=
                             fp.downwind_half_angle)
              return CandidateVerdict::kDownwind;
          }
          {
            const double dx = fire.center.x - cannon.x, dy = fire.center.y - cannon.y;
            const double len = std::hypot(dx, dy);
            const double reach = len - fire.radius - fp.los_margin;  // checked part of the jet
            if (reach > 0 &&
                !segment_cells_free(obstacles, cannon,
                                    {cannon.x + dx / len * reach, cannon.y + dy / len * reach}))
              return CandidateVerdict::kLineOfSight;
          }
          if (!checker.pose_free(c.pose)) return CandidateVerdict::kBlocked;
          const double gs = geodesic_at(grid, from_shooter, {c.pose.x, c.pose.y});
          // From the hose's coupling (outside the hose's heat zone) back to the source.
          const Point2 coupling{c.pose.x - sf.rear_overhang * std::cos(yaw),
                                c.pose.y - sf.rear_overhang * std::sin(yaw)};
          const double gw = geodesic_at(grid, from_source, coupling);
          if (!std::isfinite(gs) || !std::isfinite(gw)) return CandidateVerdict::kUnreachable;
          // The laid hose runs from the hose robot's stop (at most gap_max behind) to the source.
          const double hose_lb = gw / kOctile - request.gap_max - 2.0 * grid.resolution();
          if (hose_lb + 2.0 * cf.hose_end_slack > hose_length)
            return CandidateVerdict::kUnreachable;
          // The approach is at least the octile geodesic (over the straight-line factor) and
          // the obstacle-free Dubins distance from the start. No turn at either end is added:
          // a turn estimated from the fields' descent directions made the order no better in
          // brute-force comparisons (fewer fires planned within the time budget).
          const double turn_r = 1.0 / cf.shooter_robot.kappa_max;
          const double approach =
              std::max(gs / kOctile, dubins_distance(request.shooter_pose, c.pose, turn_r));
          // The hose's own turn-around: what its shortest curve to the source exceeds the
          // straight line by (a source just ahead of the shooter costs a loop; an estimate, so
          // not part of `rest`, which bounds the approach of a plan from above).
          const double straight =
              std::hypot(request.water_source.x - coupling.x, request.water_source.y - coupling.y);
          const double loop = hose_curve(coupling, wrap(yaw + kPi), cf.hose.coupling_max_angle,
                                         request.water_source, 1.0 / cf.hose.kappa_max) -
                              straight;
          c.bound = approach / request.shooter_speed + std::max(0.0, hose_lb) / request.hose_speed +
                    penalty_of +
                    (std::isfinite(loop) ? std::max(0.0, loop) : 0.0) / request.hose_speed;
          rest_of = std::max(0.0, hose_lb) / request.hose_speed + penalty_of;
          return CandidateVerdict::kNotTried;
        };
        c.verdict = verdict();
        cands.push_back(std::move(c));
        rest.push_back(rest_of);
        penalty.push_back(penalty_of);
      }
    }
  }

  // Best bound first, until no remaining bound beats the best plan.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < cands.size(); ++i)
    if (cands[i].verdict == CandidateVerdict::kNotTried) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cands[a].bound < cands[b].bound; });
  // After a candidate's mission fails, the other candidates of its bearing (the same road to
  // the fire, often the same failure) wait until the others were tried.
  std::vector<bool> bearing_failed(static_cast<std::size_t>(n_bearings), false);
  const std::size_t per_position = fp.heading_offsets.size();
  auto bearing_of = [&](std::size_t i) {
    return (i / per_position) % static_cast<std::size_t>(n_bearings);
  };
  std::vector<std::size_t> deferred;
  std::optional<MissionPlan> best;
  int best_i = -1;
  std::string first_failure;
  bool budget_hit = false;
  MissionTimings sum;
  for (std::size_t n = 0; n < order.size(); ++n) {
    const std::size_t idx = order[n];
    FireCandidate& c = cands[idx];
    if (n < order.size() - deferred.size() && bearing_failed[bearing_of(idx)] && !fp.exhaustive) {
      deferred.push_back(idx);  // tried after the others (appended below)
      order.push_back(idx);
      continue;
    }
    const double best_j = best ? cands[static_cast<std::size_t>(best_i)].objective : 0.0;
    if (best && !fp.exhaustive && c.bound * fp.bound_scale >= best_j) break;
    if (!fp.exhaustive && rep.full_plans >= fp.max_full_plans) break;
    if (cancel && cancel()) return reject(Rejection::kCancelled, "cancelled");
    if (std::chrono::duration<double>(Clock::now() - t0).count() > cf.mission_time_budget) {
      budget_hit = true;
      break;
    }
    MissionRequest sub = request;
    sub.fire.reset();
    sub.target = c.pose;
    Zone hose_heat;
    hose_heat.id = "fire heat (hose)";
    hose_heat.center = fire.center;
    hose_heat.radius = rep.hose_zone_radius;
    sub.hose_zones.push_back(hose_heat);
    // The approach time is at least the shooter route's; with the rest of the objective at
    // least rest[idx], a longer route cannot beat the best plan.
    if (best && !fp.exhaustive) sub.approach_limit = best_j - rest[idx];
    // The first candidate has its own budget; the others are planned only within time_budget
    // of the mission's start, or improve_time_budget once a pose is planned.
    const auto deadline =
        t0 + std::chrono::duration_cast<Clock::duration>(
                 std::chrono::duration<double>(best ? fp.improve_time_budget : fp.time_budget));
    const bool first_try = rep.full_plans == 0;
    if (!first_try && !fp.exhaustive && Clock::now() >= deadline) {
      budget_hit = !best;
      break;
    }
    const CancelFn inner_cancel = [&]() {
      return (cancel && cancel()) || (!first_try && !fp.exhaustive && Clock::now() >= deadline);
    };
    const auto tc = Clock::now();
    MissionPlan p = inner.plan(sub, inner_cancel);
    c.plan_ms = ms_since(tc);
    ++rep.full_plans;
    sum.shooter_ms += p.timing.shooter_ms;
    sum.hose_ms += p.timing.hose_ms;
    sum.map_ms += p.timing.map_ms;
    sum.rollback_ms += p.timing.rollback_ms;
    sum.core_plans += p.timing.core_plans;
    if (p.state == MissionState::kPlanned) {
      // The laid hose stays out of the hose's heat zone (its rollback was planned around it;
      // the piece from the coupling to the touchdown is checked here).
      for (const Pose2D& h : p.laid_hose.points)
        if (std::hypot(h.x - fire.center.x, h.y - fire.center.y) < rep.hose_zone_radius - 1e-6) {
          p.state = MissionState::kRejected;
          p.rejection = Rejection::kHoseInHeatZone;
          p.reason = "the laid hose enters the hose's heat zone (" + fmt(rep.hose_zone_radius) +
                     " m around the fire)";
          break;
        }
    }
    if (p.state != MissionState::kPlanned) {
      if (p.rejection == Rejection::kCancelled) {
        if (cancel && cancel()) return reject(Rejection::kCancelled, "cancelled");
        budget_hit = true;  // the deadline: this candidate stays not tried
        break;
      }
      if (p.rejection == Rejection::kNotBetter) {
        c.verdict = CandidateVerdict::kWorse;
        c.reason = p.reason;
        continue;
      }
      c.verdict = CandidateVerdict::kMissionFailed;
      bearing_failed[bearing_of(idx)] = true;
      c.reason = std::string(to_string(p.rejection)) + ": " + p.reason;
      if (first_failure.empty()) first_failure = c.reason;
      continue;
    }
    c.objective = p.mission_time + penalty[idx];
    c.approach_time = p.approach_time;
    c.rollback_time = p.rollback_time;
    c.verdict = CandidateVerdict::kQualified;
    if (!best || c.objective < cands[static_cast<std::size_t>(best_i)].objective) {
      best = std::move(p);
      best_i = static_cast<int>(idx);
    }
  }
  for (const FireCandidate& c : cands) ++rep.counts[static_cast<std::size_t>(c.verdict)];

  auto counts_text = [&]() {
    std::string s;
    for (std::size_t v = 0; v < rep.counts.size(); ++v) {
      if (!rep.counts[v]) continue;
      if (!s.empty()) s += ", ";
      s += std::string(to_string(static_cast<CandidateVerdict>(v))) + " " +
           std::to_string(rep.counts[v]);
    }
    return s;
  };
  if (!best) {
    std::string reason = "no shooting pose meets every rule: " + std::to_string(cands.size()) +
                         " candidates (" + counts_text() + ")";
    if (!first_failure.empty()) reason += "; first mission failure: " + first_failure;
    if (budget_hit) reason += "; the fire mission's time budget ran out";
    out.fire = std::move(rep);
    out.timing.shooter_ms = sum.shooter_ms;
    out.timing.hose_ms = sum.hose_ms;
    out.timing.rollback_ms = sum.rollback_ms;
    out.timing.core_plans = sum.core_plans;
    return reject(
        budget_hit && first_failure.empty() ? Rejection::kTimeBudget : Rejection::kNoShootingPose,
        reason);
  }
  FireCandidate& chosen = cands[static_cast<std::size_t>(best_i)];
  chosen.verdict = CandidateVerdict::kChosen;
  --rep.counts[static_cast<std::size_t>(CandidateVerdict::kQualified)];
  ++rep.counts[static_cast<std::size_t>(CandidateVerdict::kChosen)];
  rep.chosen = best_i;
  rep.objective = chosen.objective;
  rep.flux = chosen.flux;
  rep.cannon = {chosen.pose.x + fp.cannon_offset * std::cos(chosen.pose.yaw),
                chosen.pose.y + fp.cannon_offset * std::sin(chosen.pose.yaw)};
  {
    const double dx = fire.center.x - rep.cannon.x, dy = fire.center.y - rep.cannon.y;
    const double len = std::hypot(dx, dy);
    rep.aim_point = {fire.center.x - dx / len * fire.radius,
                     fire.center.y - dy / len * fire.radius};
  }
  const double bearing_off = wrap(
      std::atan2(fire.center.y - rep.cannon.y, fire.center.x - rep.cannon.x) - chosen.pose.yaw);
  rep.summary = "shooting pose (" + fmt(chosen.pose.x) + ", " + fmt(chosen.pose.y) + ", " +
                fmt(chosen.pose.yaw * 180.0 / kPi) + " deg): water flows after " +
                fmt(best->mission_time) + " s (approach " + fmt(best->approach_time) +
                " s, rollback " + fmt(best->rollback_time) + " s), " +
                (rep.full_plans == 1
                     ? std::string("the only candidate planned (no other bound was "
                                   "better)")
                     : "the least of " + std::to_string(rep.full_plans) + " candidates planned") +
                "; " + fmt(chosen.edge_distance) + " m from the fire's edge, cannon " +
                fmt(bearing_off * 180.0 / kPi) + " deg off the heading, " + fmt(chosen.flux) +
                " kW/m^2 (limit " + fmt(fp.robot_heat_limit) + ")" +
                (rep.wind_applies ? ", not downwind" : "") + "; " + std::to_string(cands.size()) +
                " candidates (" + counts_text() + ")";
  MissionPlan result = std::move(*best);
  result.mission_id = request.mission_id;
  result.fire = std::move(rep);
  result.timing.shooter_ms = sum.shooter_ms;
  result.timing.hose_ms = sum.hose_ms;
  result.timing.map_ms += out.timing.map_ms;
  result.timing.rollback_ms = sum.rollback_ms;
  result.timing.core_plans = sum.core_plans;
  result.timing.total_ms = ms_since(t0);
  return result;
}

}  // namespace ffrs::coordinator::detail
