#include "ffrs_core/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

#include "ffrs_core/dubins.hpp"
#include "ffrs_core/polyline.hpp"

namespace ffrs {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
    case PlanStatus::kStartOutsideMap:
      return "start_outside_map";
    case PlanStatus::kGoalOutsideMap:
      return "goal_outside_map";
    case PlanStatus::kStartInCollision:
      return "start_in_collision";
    case PlanStatus::kGoalInCollision:
      return "goal_in_collision";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kInvalidPath:
      return "invalid_path";
    case PlanStatus::kCancelled:
      return "cancelled";
  }
  return "?";
}

const char* to_string(PathSource s) {
  switch (s) {
    case PathSource::kNone:
      return "none";
    case PathSource::kSmoothed:
      return "smoothed";
    case PathSource::kEarlierIterate:
      return "earlier_iterate";
    case PathSource::kUnsmoothed:
      return "unsmoothed";
  }
  return "?";
}

bool validate(const PlannerParams& p, std::string* error) {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!validate(p.robot, error)) return false;
  const SearchParams& s = p.search;
  if (!(s.xy_resolution > 0 && s.xy_resolution <= 10))
    return fail("search.xy_resolution must be in (0, 10] m");
  if (s.heading_bins < 8 || s.heading_bins > 720)
    return fail("search.heading_bins must be in [8, 720]");
  if (!(s.step > 0 && s.step <= 20)) return fail("search.step must be in (0, 20] m");
  if (s.curvature_steps < 1 || s.curvature_steps > 10)
    return fail("search.curvature_steps must be in [1, 10]");
  if (!(s.curve_penalty >= 0 && s.curve_penalty <= 10))
    return fail("search.curve_penalty must be in [0, 10]");
  if (!(s.switch_penalty >= 0 && s.switch_penalty <= 100))
    return fail("search.switch_penalty must be in [0, 100] m");
  if (!(s.heuristic_weight >= 1 && s.heuristic_weight <= 10))
    return fail("search.heuristic_weight must be in [1, 10]");
  if (s.escalate_every < 0) return fail("search.escalate_every must be >= 0");
  if (!(s.escalate_factor >= 1 && s.escalate_factor <= 10))
    return fail("search.escalate_factor must be in [1, 10]");
  if (!(s.max_heuristic_weight >= s.heuristic_weight && s.max_heuristic_weight <= 20))
    return fail("search.max_heuristic_weight must be in [heuristic_weight, 20]");
  if (s.enclosure_check_after < 0) return fail("search.enclosure_check_after must be >= 0");
  if (s.enclosure_budget < 1 || s.enclosure_budget > 10000000)
    return fail("search.enclosure_budget must be in [1, 1e7]");
  if (s.enclosure_recheck_after < 0) return fail("search.enclosure_recheck_after must be >= 0");
  if (s.enclosure_recheck_budget < 1 || s.enclosure_recheck_budget > 10000000)
    return fail("search.enclosure_recheck_budget must be in [1, 1e7]");
  if (s.shortcut_checks < 0 || s.shortcut_checks > 100000)
    return fail("search.shortcut_checks must be in [0, 100000]");
  if (!(s.heuristic_cell >= 0 && s.heuristic_cell <= 10))
    return fail("search.heuristic_cell must be in [0, 10] m");
  if (s.shortcut_passes < 1 || s.shortcut_passes > 10)
    return fail("search.shortcut_passes must be in [1, 10]");
  if (!(s.shortcut_gentle_factor >= 0 && s.shortcut_gentle_factor <= 10))
    return fail("search.shortcut_gentle_factor must be in [0, 10]");
  if (s.backward_after < 0) return fail("search.backward_after must be >= 0");
  if (s.backward_budget < 1 || s.backward_budget > 10000000)
    return fail("search.backward_budget must be in [1, 1e7]");
  if (!(s.analytic_every >= 1e-3 && s.analytic_every <= 1e6))
    return fail("search.analytic_every must be in [1e-3, 1e6] m");
  if (!(s.clearance >= 0 && s.clearance <= 20))
    return fail("search.clearance must be in [0, 20] m");
  if (!(s.clearance_soft >= 0 && s.clearance_soft <= 20))
    return fail("search.clearance_soft must be in [0, 20] m");
  if (!(s.clearance_weight >= 0 && s.clearance_weight <= 100))
    return fail("search.clearance_weight must be in [0, 100]");
  if (!(s.clearance_tight >= 0 && s.clearance_tight <= s.clearance + s.clearance_soft))
    return fail("search.clearance_tight must be in [0, clearance + clearance_soft] m");
  if (!(s.clearance_tight_weight >= 0 && s.clearance_tight_weight <= 100))
    return fail("search.clearance_tight_weight must be in [0, 100]");
  if (!(s.clearance_end_zone >= 0 && s.clearance_end_zone <= 100))
    return fail("search.clearance_end_zone must be in [0, 100] m");
  if (s.shot_patience < 0 || s.shot_patience > 10000000)
    return fail("search.shot_patience must be in [0, 1e7]");
  if (s.max_expansions < 1) return fail("search.max_expansions must be positive");
  if (!(s.time_budget > 0 && s.time_budget <= 3600))
    return fail("search.time_budget must be in (0, 3600] s");
  const SmootherParams& m = p.smoother;
  if (!(m.w_obstacle >= 0 && m.w_curvature >= 0 && m.w_smoothness >= 0) ||
      !std::isfinite(m.w_obstacle + m.w_curvature + m.w_smoothness))
    return fail("smoother weights must be finite and >= 0");
  if (!(m.d_max >= 0 && m.d_max <= 100)) return fail("smoother.d_max must be in [0, 100] m");
  if (m.max_iterations < 0 || m.max_iterations > 100000)
    return fail("smoother.max_iterations must be in [0, 100000]");
  if (!(m.x_sat >= 0 && m.x_sat <= 1000)) return fail("smoother.x_sat must be in [0, 1000]");
  if (!(m.alpha > 0 && m.alpha <= 10)) return fail("smoother.alpha must be in (0, 10]");
  if (!(m.max_step > 0 && m.max_step <= 10)) return fail("smoother.max_step must be in (0, 10] m");
  if (!(m.direction_length >= 0 && m.direction_length <= 100))
    return fail("smoother.direction_length must be in [0, 100] m");
  if (!(m.kbar_tolerance >= 0 && m.kbar_tolerance <= 1))
    return fail("smoother.kbar_tolerance must be in [0, 1]");
  if (!(p.kappa_margin >= 0 && p.kappa_margin < 0.5))
    return fail("kappa_margin must be in [0, 0.5)");
  if (!(p.smoother_kappa_margin >= 0 && p.smoother_kappa_margin < 0.5))
    return fail("smoother_kappa_margin must be in [0, 0.5)");
  if (!(p.path_spacing >= 0.05 && p.path_spacing <= 1.0))
    return fail("path_spacing must be in [0.05, 1] m");
  if (!(p.lead_length >= 0 && p.lead_length <= 10)) return fail("lead_length must be in [0, 10] m");
  if (!(p.collision_margin >= 0 && p.collision_margin <= 2))
    return fail("collision_margin must be in [0, 2] m");
  if (!(p.validation_margin >= 0 && p.validation_margin <= p.collision_margin + 1e-12))
    return fail("validation_margin must be in [0, collision_margin] m");
  if (!(p.tight_margin >= p.validation_margin && p.tight_margin <= p.collision_margin))
    return fail("tight_margin must be in [validation_margin, collision_margin] m");
  if (!(p.tight_kappa_margin >= 0 && p.tight_kappa_margin <= p.kappa_margin))
    return fail("tight_kappa_margin must be in [0, kappa_margin]");
  if (!(p.final_margin >= p.validation_margin && p.final_margin <= p.tight_margin))
    return fail("final_margin must be in [validation_margin, tight_margin] m");
  if (!(p.enclosure_erosion >= 0.0 &&
        p.enclosure_erosion < 0.25 * std::min(p.robot.footprint.width, p.robot.footprint.length)))
    return fail("enclosure_erosion must be in [0, a quarter of the footprint's shorter side) m");
  if (!(p.normal_share > 0 && p.normal_share <= 1)) return fail("normal_share must be in (0, 1]");
  if (!(p.clearance_compare_gain >= 0 && p.clearance_compare_gain <= 10))
    return fail("clearance_compare_gain must be in [0, 10]");
  if (!(p.repair_margin >= 0 && p.repair_margin <= 5))
    return fail("repair_margin must be in [0, 5] m");
  if (!(p.repair_window > 0 && p.repair_window <= 1000))
    return fail("repair_window must be in (0, 1000] m");
  if (!(p.repair_end_zone >= 0 && p.repair_end_zone <= 1000))
    return fail("repair_end_zone must be in [0, 1000] m");
  if (!(p.repair_extra >= 0 && p.repair_extra <= 10))
    return fail("repair_extra must be in [0, 10]");
  if (!(p.repair_time >= 0 && p.repair_time <= 100)) return fail("repair_time must be in [0, 100]");
  if (!(p.repair_time_max >= 0 && p.repair_time_max <= 10))
    return fail("repair_time_max must be in [0, 10] s");
  if (!(p.clearance_compare_density >= 0 && p.clearance_compare_density <= 1e6))
    return fail("clearance_compare_density must be in [0, 1e6] 1/m");
  if (!(p.clearance_compare_time >= 0 && p.clearance_compare_time <= 10))
    return fail("clearance_compare_time must be in [0, 10]");
  if (!(p.clearance_compare_max >= 0 && p.clearance_compare_max <= 60))
    return fail("clearance_compare_max must be in [0, 60] s");
  if (!(p.tight_step > 0 && p.tight_step <= 20)) return fail("tight_step must be in (0, 20] m");
  if (!(p.tight_heading_bins == 0 || (p.tight_heading_bins >= 8 && p.tight_heading_bins <= 1440)))
    return fail("tight_heading_bins must be 0 (the search's) or in [8, 1440]");
  if (!(p.max_heading_error > 0 && p.max_heading_error <= kPi))
    return fail("max_heading_error must be in (0, pi] rad");
  return true;
}

Planner::Planner(std::shared_ptr<const MapContext> map, const PlannerParams& params)
    : map_(std::move(map)), params_(params) {
  if (!map_) {
    params_error_ = "no map";
    return;
  }
  if (!validate(params_, &params_error_)) return;
  params_error_.clear();
  const double kmax = params_.robot.kappa_max;
  const double ksearch = (1.0 - params_.kappa_margin) * kmax;
  search_checker_ =
      std::make_shared<CollisionChecker>(map_, params_.robot.footprint, params_.collision_margin);
  validation_checker_ =
      std::make_shared<CollisionChecker>(map_, params_.robot.footprint, params_.validation_margin);
  // Spacing of collision checks so that the inflation covers the footprint between two checks:
  // a footprint point moves at most (1 + r * kappa) per metre of arc, r the farthest corner.
  const Footprint& f = params_.robot.footprint;
  const double r_corner = std::hypot(std::max(f.front(), f.rear_overhang), 0.5 * f.width);
  // Part of the margin is reserved for the chord-heading rotation at the finest output spacing.
  const double chord_reserve = r_corner * 0.25 * params_.path_spacing * 0.5 * ksearch;
  auto check_step_for = [&](double margin) {
    return std::clamp(2.0 * std::max(margin - params_.validation_margin - chord_reserve, 0.01) /
                          (1.0 + r_corner * ksearch),
                      0.02, 0.5);
  };
  const double check_step = check_step_for(params_.collision_margin);
  // 2-D heuristic cells: the robot's half width must fit around the cell centre.
  // A rear-axle point with true clearance 0.5 w lies in a cell whose centre is at most
  // 0.71 res away; the distance field counts centre to centre: 0.5 w - 0.21 res is conservative.
  const double clearance = std::max(0.0, 0.5 * f.width - 0.21 * map_->grid.resolution());
  // One 2-D heuristic for all searches (they never run at once): its per-cell buffers are the
  // planner's largest allocation.
  auto heuristic =
      std::make_shared<ObstacleHeuristic>(map_, clearance, params_.search.heuristic_cell);
  heuristic->set_clearance_cost(
      params_.search.clearance > 0 ? params_.search.clearance + params_.search.clearance_soft : 0.0,
      params_.search.clearance_weight, 0.5 * f.width, params_.search.clearance_end_zone,
      params_.search.clearance_tight, params_.search.clearance_tight_weight);
  // The backward reachability's pruning is approximate (one representative pose per bin): the
  // last search of a request runs without it, so it is off here when no retry follows.
  SearchParams normal = params_.search;
  if (!params_.tight_retry) normal.backward_after = 0;
  search_ =
      std::make_unique<HybridAStar>(map_, search_checker_, normal, ksearch, check_step, heuristic);
  if (params_.tight_retry) {
    SearchParams tp = params_.search;
    tp.step = params_.tight_step;
    if (params_.tight_heading_bins > 0) tp.heading_bins = params_.tight_heading_bins;
    tp.curvature_steps = params_.search.curvature_steps + 1;
    tp.enclosure_check_after = 1;  // the normal search already failed: check at once
    // A second, larger enclosure check once the retry has not succeeded quickly: its verdict is
    // final, and it costs only the retries that need many expansions.
    if (tp.enclosure_recheck_after == 0) tp.enclosure_recheck_after = 5000;
    const double ktight = (1.0 - params_.tight_kappa_margin) * kmax;
    Footprint eroded = params_.robot.footprint;
    eroded.length -= 2.0 * params_.enclosure_erosion;
    eroded.width -= 2.0 * params_.enclosure_erosion;
    eroded.rear_overhang -= params_.enclosure_erosion;
    const auto enclosure_checker = std::make_shared<CollisionChecker>(map_, eroded, 0.0);
    auto make = [&](double margin, const SearchParams& sp,
                    std::shared_ptr<const CollisionChecker>* checker) {
      *checker = std::make_shared<CollisionChecker>(map_, params_.robot.footprint, margin);
      auto s = std::make_unique<HybridAStar>(map_, *checker, sp, ktight, check_step_for(margin),
                                             heuristic);
      // A retry's verdict "goal enclosed" should hold for every path validation would accept:
      // the robot's own maximum curvature, and a footprint eroded by `enclosure_erosion`,
      // because the check keeps one pose per bin and can miss a passage the exact footprint
      // clears by centimetres (public-petrochem query 47: 0.07 m along a wall at R = 5.05 m).
      s->set_enclosure_model(enclosure_checker, kmax, 0.05);
      return s;
    };
    // The backward reachability runs on the search bins, whose representatives can miss a
    // narrow connection: the last search relies on the exact enclosure check alone.
    if (!params_.final_retry) tp.backward_after = 0;
    tight_search_ = make(params_.tight_margin, tp, &tight_checker_);
    if (params_.final_retry) {
      tp.backward_after = 0;
      // The tight retry's first enclosure check (same model, same budget) already failed to
      // prove anything: only the larger recheck can add a verdict.
      tp.enclosure_check_after = 0;
      final_search_ = make(params_.final_margin, tp, &final_checker_);
    }
  }
  if (params_.repair_margin > params_.collision_margin) {
    SearchParams rp = params_.search;
    rp.backward_after = 0;
    rp.enclosure_check_after = 500;  // a stretch the margin cannot pass fails early
    rp.max_expansions = std::min(rp.max_expansions, 20000);
    repair_checker_ = std::make_shared<CollisionChecker>(map_, f, params_.repair_margin);
    repair_search_ = std::make_unique<HybridAStar>(
        map_, repair_checker_, rp, ksearch, check_step_for(params_.repair_margin), heuristic);
  }
  SmootherParams sp = params_.smoother;
  sp.kappa_max = (1.0 - params_.smoother_kappa_margin) * kmax;
  sp.kappa_limit = 0.995 * kmax;
  smoother_ = std::make_unique<Smoother>(map_, sp);
}

Planner::~Planner() = default;

PlanResult Planner::plan(const Pose2D& start, const Pose2D& goal, const CancelFn& cancel,
                         double time_budget) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult r;
  try {
    r = plan_impl(start, goal, cancel, time_budget);
  } catch (const std::bad_alloc&) {
    r = PlanResult{};
    r.status = PlanStatus::kInvalidInput;
    r.reason = "out of memory while planning";
  } catch (const std::exception& e) {
    r = PlanResult{};
    r.status = PlanStatus::kInvalidInput;
    r.reason = std::string("internal error: ") + e.what();
  }
  r.total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {
std::vector<Point2> to_points(const Path& p) {
  std::vector<Point2> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) out[i] = {p[i].x, p[i].y};
  return out;
}
Path to_path(const std::vector<Point2>& pts, const Pose2D& start, const Pose2D& goal) {
  Path p(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) p[i] = {pts[i].x, pts[i].y, 0.0};
  assign_yaws(&p, start.yaw, goal.yaw);
  return p;
}
}  // namespace

namespace {
// Pose at arc length s [m] along a chain from `start` (clamped to the chain).
Pose2D chain_pose(const Pose2D& start, const std::vector<ArcSegment>& segs, double s) {
  Pose2D p = start;
  for (const ArcSegment& g : segs) {
    if (s <= g.length) return propagate(p, g.kappa, std::max(0.0, s));
    p = propagate(p, g.kappa, g.length);
    s -= g.length;
  }
  return p;
}
// The chain's segments over arc length [a, b] [m] (the segments cut at a and b).
std::vector<ArcSegment> chain_part(const std::vector<ArcSegment>& segs, double a, double b) {
  std::vector<ArcSegment> out;
  double s0 = 0.0;
  for (const ArcSegment& g : segs) {
    const double s1 = s0 + g.length;
    const double lo = std::max(a, s0), hi = std::min(b, s1);
    if (hi - lo > 1e-9) out.push_back({g.kappa, hi - lo});
    s0 = s1;
  }
  return out;
}
}  // namespace

int Planner::repair_grazes(const Pose2D& start, std::vector<ArcSegment>* segs,
                           std::chrono::steady_clock::time_point t0,
                           std::chrono::steady_clock::time_point deadline, const CancelFn& cancel) {
  using clock = std::chrono::steady_clock;
  const double total = total_length(*segs);
  const double zone = params_.repair_end_zone, window = params_.repair_window;
  if (total <= 2.0 * zone) return 0;
  // Stretches [first, last] of grazing poses, sampled every 0.2 m; stretches closer than the
  // window share one repair.
  std::vector<std::pair<double, double>> grazes;
  const int n = static_cast<int>(std::ceil((total - 2.0 * zone) / 0.2));
  const double step = (total - 2.0 * zone) / std::max(1, n);
  Pose2D seg_start = start;  // pose at arc length s0, the start of segment k
  double s0 = 0.0;
  std::size_t k = 0;
  for (int q = 0; q <= n; ++q) {
    const double s = zone + step * q;
    while (k + 1 < segs->size() && s > s0 + (*segs)[k].length) {
      seg_start = propagate(seg_start, (*segs)[k].kappa, (*segs)[k].length);
      s0 += (*segs)[k].length;
      ++k;
    }
    if (repair_checker_->pose_free(propagate(seg_start, (*segs)[k].kappa, s - s0))) continue;
    if (!grazes.empty() && s - grazes.back().second < 2.0 * window)
      grazes.back().second = s;
    else
      grazes.push_back({s, s});
  }
  int repaired = 0;
  // The first and last 0.5 m stay where a repair can do without them (the straight lead-in and
  // lead-out where they fit, else the start of the first and the end of the last segment): they
  // hold the requested headings at the ends of the sampled path. A repair that fails without
  // them is tried once more to the exact end.
  const double keep = std::max(0.5, params_.lead_length);
  const double first = std::min(segs->front().length, keep);
  const double last = std::min(segs->back().length, keep);
  // From the last stretch back, so that the arc lengths of the ones before stay valid.
  for (auto it = grazes.rbegin(); it != grazes.rend(); ++it) {
    const double len = total_length(*segs);
    // Repairs [a, b] within [lo, hi]; false when none fits or is short enough.
    auto attempt = [&](double lo, double hi) {
      if (hi - lo < 1.0) return false;
      // Ends: the nearest poses the margin leaves free, at most a window farther out.
      double a = std::clamp(it->first - window, lo, hi);
      double b = std::clamp(it->second + window, lo, hi);
      while (a > lo && a > it->first - 2.0 * window &&
             !repair_checker_->pose_free(chain_pose(start, *segs, a)))
        a = std::max(lo, a - 1.0);
      while (b < hi && b < it->second + 2.0 * window &&
             !repair_checker_->pose_free(chain_pose(start, *segs, b)))
        b = std::min(hi, b + 1.0);
      if (b - a < 1.0) return false;
      const Pose2D pa = chain_pose(start, *segs, a), pb = chain_pose(start, *segs, b);
      if (!repair_checker_->pose_free(pa) || !repair_checker_->pose_free(pb)) return false;
      const auto now = clock::now();
      if (now >= deadline) return false;
      const double spent = std::chrono::duration<double>(now - t0).count();
      const double budget =
          std::clamp(params_.repair_time * spent, std::min(0.005, params_.repair_time_max),
                     params_.repair_time_max);
      const auto dl = std::min(deadline, now + std::chrono::duration_cast<clock::duration>(
                                                   std::chrono::duration<double>(budget)));
      // Without the clearance cost (the margin keeps the distance), so that the cost limit is
      // a limit on length (with the 2-D heuristic's excess of up to 8 % and a cell): a stretch
      // whose only wide way is a long detour fails fast.
      const double allowed = (b - a) * (1.0 + params_.repair_extra) + 1.0;
      const SearchResult rs = repair_search_->search(
          pa, pb, dl, cancel, false, 1.0824 * allowed + 2.0 * map_->grid.resolution());
      if (rs.status != SearchStatus::kOk || rs.length > allowed) return false;
      std::vector<ArcSegment> out = chain_part(*segs, 0.0, a);
      out.insert(out.end(), rs.segments.begin(), rs.segments.end());
      const std::vector<ArcSegment> rest = chain_part(*segs, b, len);
      out.insert(out.end(), rest.begin(), rest.end());
      *segs = std::move(out);
      return true;
    };
    const bool at_start = it->first - window <= first, at_end = it->second + window >= len - last;
    if (attempt(first, len - last) ||
        ((at_start || at_end) && attempt(at_start ? 0.0 : first, at_end ? len : len - last)))
      ++repaired;
    if (clock::now() >= deadline) break;
  }
  return repaired;
}

SearchResult Planner::run_search(int stage, const Pose2D& start, const Pose2D& goal,
                                 std::chrono::steady_clock::time_point deadline,
                                 const CancelFn& cancel, std::vector<ArcSegment>* segs,
                                 bool clearance_cost) {
  const CollisionChecker& checker = stage == 0   ? *search_checker_
                                    : stage == 1 ? *tight_checker_
                                                 : *final_checker_;
  HybridAStar& search = stage == 0 ? *search_ : stage == 1 ? *tight_search_ : *final_search_;
  // Straight lead-in and lead-out where they fit: the first and last segments then point
  // exactly along the start and goal headings.
  const double lead = stage == 0 ? params_.lead_length : 0.0;
  Pose2D s1 = start, g1 = goal;
  bool lead_in = false, lead_out = false;
  if (lead > 0) {
    const Pose2D q = propagate(start, 0.0, lead);
    if (checker.segment_free({start.x, start.y}, {q.x, q.y}, 0.05)) {
      s1 = q;
      lead_in = true;
    }
    const Pose2D e = propagate(goal, 0.0, -lead);
    if (checker.segment_free({e.x, e.y}, {goal.x, goal.y}, 0.05)) {
      g1 = e;
      lead_out = true;
    }
  }
  SearchResult sr = search.search(s1, g1, deadline, cancel, clearance_cost);
  segs->clear();
  if (sr.status != SearchStatus::kOk) return sr;
  if (lead_in) segs->push_back({0.0, lead});
  segs->insert(segs->end(), sr.segments.begin(), sr.segments.end());
  if (lead_out) segs->push_back({0.0, lead});
  return sr;
}

PlanResult Planner::plan_impl(const Pose2D& start, const Pose2D& goal, const CancelFn& cancel,
                              double time_budget) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  PlanResult r;
  auto done = [&r](PlanStatus s, std::string why) {
    r.status = s;
    r.reason = std::move(why);
    return r;
  };
  if (!params_error_.empty()) return done(PlanStatus::kInvalidInput, params_error_);
  if (!is_finite(start)) return done(PlanStatus::kInvalidInput, "start pose is not finite");
  if (!is_finite(goal)) return done(PlanStatus::kInvalidInput, "goal pose is not finite");
  const GridMap& grid = map_->grid;
  if (!grid.contains(start.x, start.y))
    return done(PlanStatus::kStartOutsideMap, "start position lies outside the map");
  if (!grid.contains(goal.x, goal.y))
    return done(PlanStatus::kGoalOutsideMap, "goal position lies outside the map");
  if (!validation_checker_->pose_free(start))
    return done(PlanStatus::kStartInCollision,
                "start footprint overlaps an occupied or unknown cell or leaves the map");
  if (!validation_checker_->pose_free(goal))
    return done(PlanStatus::kGoalInCollision,
                "goal footprint overlaps an occupied or unknown cell or leaves the map");
  if (std::hypot(goal.x - start.x, goal.y - start.y) < 1e-6 &&
      std::abs(normalize_angle(goal.yaw - start.yaw)) < 1e-6) {
    r.path = {start};
    r.source = PathSource::kUnsmoothed;
    return done(PlanStatus::kOk, "start equals goal");
  }

  const auto deadline =
      t0 + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(
               time_budget > 0 && std::isfinite(time_budget) ? std::min(time_budget, 3600.0)
                                                             : params_.search.time_budget));
  std::vector<ArcSegment> segs;
  const int stages = !tight_search_ ? 1 : final_search_ ? 3 : 2;
  // Every search but the last may run for `normal_share` of the time left when it starts (the
  // normal search half the budget, a tight retry after a normal search that used its half a
  // quarter, more after one that failed at once); the last gets whatever is left.
  auto stage_deadline = [&](int stage) {
    if (stage == stages - 1) return deadline;
    const auto now = clock::now();
    if (now >= deadline) return deadline;
    return now +
           std::chrono::duration_cast<clock::duration>((deadline - now) * params_.normal_share);
  };
  SearchResult sr = run_search(0, start, goal, stage_deadline(0), cancel, &segs);
  bool plain = false;
  if (sr.status == SearchStatus::kOk && params_.clearance_compare && params_.search.clearance > 0 &&
      params_.search.clearance_weight > 0) {
    // The same query without the clearance cost, kept when it is cheaper under the cost. Not
    // tried when the path's cost is within clearance_compare_gain of the obstacle-free Dubins
    // distance, a lower bound of every path's length and so of its cost.
    const Point2 a{start.x, start.y}, b{goal.x, goal.y};
    const double cost = search_->chain_cost(start, segs, a, b);
    const double floor = dubins_distance(start, goal, 1.0 / params_.robot.kappa_max);
    if (cost > (1.0 + params_.clearance_compare_gain) * floor &&
        static_cast<double>(sr.expansions) >= params_.clearance_compare_density * cost) {
      const auto now = clock::now();
      const double first_s = std::chrono::duration<double>(now - t0).count();
      const double allow = std::clamp(first_s * params_.clearance_compare_time, 0.005,
                                      std::max(0.005, params_.clearance_compare_max));
      const auto plain_deadline = std::min(
          stage_deadline(0),
          now + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(allow)));
      std::vector<ArcSegment> plain_segs;
      const SearchResult pr = run_search(0, start, goal, plain_deadline, cancel, &plain_segs,
                                         /*clearance_cost=*/false);
      sr.expansions += pr.expansions;
      if (pr.status == SearchStatus::kCancelled) {
        sr.status = SearchStatus::kCancelled;
        sr.reason = pr.reason;
      } else if (pr.status == SearchStatus::kOk &&
                 search_->chain_cost(start, plain_segs, a, b) < cost) {
        segs = std::move(plain_segs);
        plain = true;
      }
    }
  }
  static const char* const kStageName[3] = {"", "tight retry", "final retry"};
  for (int stage = 1; stage < stages; ++stage) {
    const bool retry = sr.status == SearchStatus::kNoPath || sr.status == SearchStatus::kTimeout ||
                       sr.status == SearchStatus::kExpansionLimit;
    // A retry's enclosure verdict used the eroded footprint, looser than any later retry's
    // margin: the final retry would only repeat it.
    if (!retry || (stage == 2 && sr.enclosure_proof) || clock::now() >= deadline) break;
    std::vector<ArcSegment> retry_segs;
    SearchResult tr = run_search(stage, start, goal, stage_deadline(stage), cancel, &retry_segs,
                                 params_.retry_clearance_cost);
    tr.expansions += sr.expansions;
    tr.stage = stage;
    if (tr.status != SearchStatus::kOk)
      tr.reason = sr.reason + "; " + kStageName[stage] + ": " + tr.reason;
    sr = std::move(tr);
    segs = std::move(retry_segs);
  }
  if (sr.status == SearchStatus::kOk && sr.stage == 0 && repair_search_)
    r.repairs = repair_grazes(start, &segs, t0, stage_deadline(0), cancel);
  r.expansions = sr.expansions;
  r.plain_search = plain;
  r.search_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  if (sr.status == SearchStatus::kNoPath) return done(PlanStatus::kNoPath, sr.reason);
  if (sr.status == SearchStatus::kCancelled) return done(PlanStatus::kCancelled, sr.reason);
  if (sr.status != SearchStatus::kOk) return done(PlanStatus::kTimeout, sr.reason);

  ValidationParams vp;
  // A hair below the limit, so that the 1e-6 m rounding of a written path cannot push a point
  // over it (1e-6 m moves the curvature of 0.125 m segments by ~1e-4 1/m).
  vp.kappa_max = params_.robot.kappa_max * (1.0 - 1e-3);
  vp.max_spacing = 1.0;
  vp.max_heading_error = params_.max_heading_error;
  auto accept = [&](Path p, PathSource src, const ValidationReport& rep) {
    r.path = std::move(p);
    r.source = src;
    r.validation = rep;
    r.length = polyline_length(r.path);
  };

  // The search certified the exact curve with an inflated footprint; a polyline sampled from it
  // turns the footprint to each chord's heading, which moves its corners by about
  // r * spacing / (2 R). When that breaks a tight passage, sample finer (up to 4x; up to 16x
  // for a path of the final retry, whose 0.03 m margin leaves 1 cm above the validation's,
  // while the output stays below kMaxPoints points).
  const auto t1 = clock::now();
  const double total = total_length(segs);
  std::string first_failure;
  constexpr int kMaxPoints = 20000;
  const int levels = sr.stage == 2 ? 5 : 3;
  for (int level = 0; level < levels; ++level) {
    const double spacing = params_.path_spacing / (1 << level);
    const int n = std::max(2, static_cast<int>(std::ceil(total / spacing - 1e-9)));
    if (level > 0 && n > kMaxPoints) break;
    // The finer samplings are tried only within the request's time budget (the first always).
    if (level > 0 && clock::now() >= deadline) {
      first_failure += "; finer samplings skipped: time budget exhausted";
      break;
    }
    Path raw = sample_segments(start, segs, n);
    raw.front() = start;
    raw.back() = goal;
    assign_yaws(&raw, start.yaw, goal.yaw);
    if (level == 0) r.raw_path = raw;
    if (params_.smooth && raw.size() >= 5) {
      const SmootherResult sm = smoother_->smooth(to_points(raw), params_.fallback);
      r.smoother_iterations = sm.iterations;
      r.smoother_stop = sm.stop;
      Path cand = to_path(sm.points, start, goal);
      ValidationReport rep = validate_path(cand, start, goal, *validation_checker_, vp);
      if (rep.ok) {
        accept(std::move(cand), PathSource::kSmoothed, rep);
        break;
      }
      if (!params_.fallback) {
        accept(std::move(cand), PathSource::kSmoothed, rep);
        r.smooth_ms = std::chrono::duration<double, std::milli>(clock::now() - t1).count();
        return done(PlanStatus::kInvalidPath, "smoothed path fails validation: " + rep.reason);
      }
      if (first_failure.empty()) first_failure = "smoothed path: " + rep.reason;
      // Earlier iterates, halving back towards the unsmoothed path.
      for (int k = static_cast<int>(sm.history.size()) / 2; k >= 1; k /= 2) {
        Path c = to_path(sm.history[k], start, goal);
        ValidationReport rk = validate_path(c, start, goal, *validation_checker_, vp);
        if (rk.ok) {
          accept(std::move(c), PathSource::kEarlierIterate, rk);
          r.reason = first_failure + "; returned smoother iterate " + std::to_string(k);
          break;
        }
      }
      if (r.source != PathSource::kNone) break;
    }
    ValidationReport rr = validate_path(raw, start, goal, *validation_checker_, vp);
    if (rr.ok) {
      accept(std::move(raw), PathSource::kUnsmoothed, rr);
      if (!first_failure.empty()) r.reason = first_failure + "; returned the unsmoothed path";
      break;
    }
    if (first_failure.empty()) first_failure = "search path: " + rr.reason;
  }
  r.smooth_ms = std::chrono::duration<double, std::milli>(clock::now() - t1).count();
  if (r.source == PathSource::kNone)
    return done(PlanStatus::kInvalidPath, "no candidate passes validation: " + first_failure);
  r.status = PlanStatus::kOk;
  return r;
}

}  // namespace ffrs
