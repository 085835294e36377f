/**
 * @file path_metrics.cpp
 * @brief Independent path checker (bench README "Metric definitions"); see path_metrics.hpp.
 */
#include "ffrs_core/path_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

namespace ffrs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / kPi;

// ---------------------------------------------------------------------------------------------
// Footprint overlap (separating axis theorem, rectangle vs axis-aligned cell squares)
// ---------------------------------------------------------------------------------------------

/// Footprint rectangle at a rear-axle pose given by position and heading cosine / sine.
/// Returns true on overlap with a blocked cell (touching included) or when it leaves the map.
bool rectangle_collides(const GridMap& map, const Footprint& fp, double x, double y, double c,
                        double s) {
  const double off = fp.center_offset();
  const double cx = x + off * c;  // rectangle centre [m]
  const double cy = y + off * s;
  const double hl = 0.5 * fp.length;  // half extents along / across the heading [m]
  const double hw = 0.5 * fp.width;
  const double ac = std::fabs(c), as = std::fabs(s);
  const double ex = hl * ac + hw * as;  // half extents of the axis-aligned bounding box [m]
  const double ey = hl * as + hw * ac;

  const Point2 o = map.origin();
  const double res = map.resolution();
  // The bounding box's extremes are the corners: outside the map rectangle -> collision.
  if (cx - ex < o.x || cy - ey < o.y || cx + ex > o.x + map.size_x() ||
      cy + ey > o.y + map.size_y())
    return true;

  // Cells whose closed square meets the closed bounding box. A box edge exactly on a cell
  // boundary includes the touching cell (floor), as touching counts as overlap. Cells outside
  // the grid (only reachable by touching the border) are blocked().
  const int i0 = static_cast<int>(std::floor((cx - ex - o.x) / res));
  const int i1 = static_cast<int>(std::floor((cx + ex - o.x) / res));
  const int j0 = static_cast<int>(std::floor((cy - ey - o.y) / res));
  const int j1 = static_cast<int>(std::floor((cy + ey - o.y) / res));

  const double h = 0.5 * res;          // half edge of a cell [m]
  const double hproj = h * (ac + as);  // cell half extent projected on either rectangle axis
  const double lim_x = ex + h, lim_y = ey + h, lim_u = hl + hproj, lim_v = hw + hproj;
  for (int j = j0; j <= j1; ++j) {
    const double dy = o.y + (j + 0.5) * res - cy;
    if (std::fabs(dy) > lim_y) continue;
    for (int i = i0; i <= i1; ++i) {
      if (!map.blocked(i, j)) continue;  // fast path: free cells need no exact test
      const double dx = o.x + (i + 0.5) * res - cx;
      // Separating axes: map x, map y, heading u = (c, s), lateral v = (-s, c).
      if (std::fabs(dx) > lim_x) continue;
      if (std::fabs(dx * c + dy * s) > lim_u) continue;
      if (std::fabs(-dx * s + dy * c) > lim_v) continue;
      return true;
    }
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Dubins words, built geometrically from the turning circles (independent of dubins.cpp)
// ---------------------------------------------------------------------------------------------

/// Turning angle in [0, 2 pi); values within 1e-9 rad of a full turn are rounding noise of an
/// angle that is really 0 (e.g. a straight line) and are returned as 0.
double turn(double a) {
  const double m = mod2pi(a);
  return (m > kTwoPi - 1e-9) ? 0.0 : m;
}

Point2 left_centre(const Pose2D& p, double r) {
  return {p.x - r * std::sin(p.yaw), p.y + r * std::cos(p.yaw)};
}
Point2 right_centre(const Pose2D& p, double r) {
  return {p.x + r * std::sin(p.yaw), p.y - r * std::cos(p.yaw)};
}

void consider(CheckerDubinsPath* best, const char* word, double s0, double s1, double s2) {
  if (!(std::isfinite(s0) && std::isfinite(s1) && std::isfinite(s2))) return;
  const double len = s0 + s1 + s2;
  if (best->valid && len >= best->length()) return;
  for (int k = 0; k < 3; ++k) best->word[k] = word[k];
  best->word[3] = '\0';
  best->seg[0] = s0;
  best->seg[1] = s1;
  best->seg[2] = s2;
  best->valid = true;
}

// Geometry used below. A robot at heading psi on a left (counter-clockwise) circle of centre C
// is at C + r (sin psi, -cos psi); on a right (clockwise) circle at C + r (-sin psi, cos psi).
// Left arc from heading a to b: r * turn(b - a); right arc: r * turn(a - b).

/// Same-direction circles (LSL / RSR): the tangent is parallel to the centre line.
void csc_outer(const Pose2D& a, const Pose2D& b, double r, bool left, CheckerDubinsPath* best) {
  const Point2 c0 = left ? left_centre(a, r) : right_centre(a, r);
  const Point2 c1 = left ? left_centre(b, r) : right_centre(b, r);
  const double vx = c1.x - c0.x, vy = c1.y - c0.y;
  const double d = std::hypot(vx, vy);
  const double psi = d > 1e-12 * r ? std::atan2(vy, vx) : a.yaw;  // same circle: no first turn
  if (left)
    consider(best, "LSL", r * turn(psi - a.yaw), d, r * turn(b.yaw - psi));
  else
    consider(best, "RSR", r * turn(a.yaw - psi), d, r * turn(psi - b.yaw));
}

/// Opposite-direction circles (LSR / RSL): the inner tangent crosses the centre line; from the
/// tangent points, v = c1 - c0 = L e(psi) -+ 2 r n(psi) with n the left normal.
void csc_inner(const Pose2D& a, const Pose2D& b, double r, bool left_first,
               CheckerDubinsPath* best) {
  const Point2 c0 = left_first ? left_centre(a, r) : right_centre(a, r);
  const Point2 c1 = left_first ? right_centre(b, r) : left_centre(b, r);
  const double vx = c1.x - c0.x, vy = c1.y - c0.y;
  const double d2 = vx * vx + vy * vy;
  const double need = 4.0 * r * r;
  if (d2 < need * (1.0 - 1e-12)) return;  // circles overlap: no inner tangent
  const double straight = std::sqrt(std::max(0.0, d2 - need));
  const double tilt = std::atan2(2.0 * r, straight);
  const double base = std::atan2(vy, vx);
  if (left_first) {
    const double psi = base + tilt;
    consider(best, "LSR", r * turn(psi - a.yaw), straight, r * turn(psi - b.yaw));
  } else {
    const double psi = base - tilt;
    consider(best, "RSL", r * turn(a.yaw - psi), straight, r * turn(b.yaw - psi));
  }
}

/// Three arcs (RLR / LRL): a middle circle of radius r tangent to both end circles, its centre
/// at distance 2 r from each; both mirror solutions are tried.
void ccc(const Pose2D& a, const Pose2D& b, double r, bool right_outer, CheckerDubinsPath* best) {
  const Point2 c0 = right_outer ? right_centre(a, r) : left_centre(a, r);
  const Point2 c1 = right_outer ? right_centre(b, r) : left_centre(b, r);
  const double vx = c1.x - c0.x, vy = c1.y - c0.y;
  const double d = std::hypot(vx, vy);
  if (d > 4.0 * r * (1.0 + 1e-12)) return;
  double ux = 1.0, uy = 0.0;  // unit centre line; arbitrary when both circles coincide
  if (d > 1e-12 * r) {
    ux = vx / d;
    uy = vy / d;
  } else {
    ux = std::cos(a.yaw);
    uy = std::sin(a.yaw);
  }
  const double half = 0.5 * d;
  const double off = std::sqrt(std::max(0.0, 4.0 * r * r - half * half));
  for (double side : {1.0, -1.0}) {
    const double mx = c0.x + half * ux - side * off * uy;
    const double my = c0.y + half * uy + side * off * ux;
    const double to_mid = std::atan2(my - c0.y, mx - c0.x);  // direction c0 -> c2
    const double to_end = std::atan2(c1.y - my, c1.x - mx);  // direction c2 -> c1
    if (right_outer) {
      // Right circle c0 meets left circle c2 at heading angle(c0 -> c2) - pi/2; left c2 meets
      // right c1 at heading angle(c2 -> c1) + pi/2.
      const double ha = to_mid - 0.5 * kPi, hb = to_end + 0.5 * kPi;
      consider(best, "RLR", r * turn(a.yaw - ha), r * turn(hb - ha), r * turn(hb - b.yaw));
    } else {
      const double ha = to_mid + 0.5 * kPi, hb = to_end - 0.5 * kPi;
      consider(best, "LRL", r * turn(ha - a.yaw), r * turn(ha - hb), r * turn(b.yaw - hb));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Output helpers
// ---------------------------------------------------------------------------------------------

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  return fmt("%.10g", v);
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"') {
      out += "\\\"";
    } else if (ch == '\\') {
      out += "\\\\";
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (ch == '\r') {
      out += "\\r";
    } else if (u < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", u);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string json_stats(const Stats& s) {
  std::string out = "{\"n\": " + std::to_string(s.n);
  const std::pair<const char*, double> fields[] = {{"mean", s.mean}, {"std", s.std}, {"min", s.min},
                                                   {"p50", s.p50},   {"p90", s.p90}, {"p99", s.p99},
                                                   {"max", s.max}};
  for (const auto& f : fields)
    out += std::string(", \"") + f.first + "\": " + (s.n == 0 ? "null" : json_number(f.second));
  return out + "}";
}

double pct(std::size_t part, std::size_t whole) {
  return whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
}

void validate_inputs(const Footprint& fp, double kappa_max, const Pose2D& start,
                     const Pose2D& goal) {
  if (!std::isfinite(kappa_max) || kappa_max <= 0.0)
    throw std::invalid_argument("path_metrics: kappa_max must be finite and > 0");
  if (!std::isfinite(fp.length) || !std::isfinite(fp.width) || !std::isfinite(fp.rear_overhang) ||
      fp.length <= 0.0 || fp.width <= 0.0)
    throw std::invalid_argument("path_metrics: footprint must be finite with positive size");
  if (!is_finite(start) || !is_finite(goal))
    throw std::invalid_argument("path_metrics: start and goal must be finite");
}

/// Angle between a direction vector and a yaw, in degrees, [0, 180] (atan2 of cross and dot).
double heading_error_deg(double dx, double dy, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return std::atan2(std::fabs(dx * s - dy * c), dx * c + dy * s) * kRadToDeg;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public API
// ---------------------------------------------------------------------------------------------

bool footprint_collides(const GridMap& map, const Footprint& footprint, const Pose2D& pose) {
  return rectangle_collides(map, footprint, pose.x, pose.y, std::cos(pose.yaw), std::sin(pose.yaw));
}

CheckerDubinsPath checker_dubins_shortest(const Pose2D& start, const Pose2D& goal, double radius) {
  CheckerDubinsPath best;
  if (!is_finite(start) || !is_finite(goal) || !std::isfinite(radius) || radius <= 0.0) return best;
  csc_outer(start, goal, radius, true, &best);
  csc_outer(start, goal, radius, false, &best);
  csc_inner(start, goal, radius, true, &best);
  csc_inner(start, goal, radius, false, &best);
  ccc(start, goal, radius, true, &best);
  ccc(start, goal, radius, false, &best);
  return best;
}

double checker_dubins_length(const Pose2D& start, const Pose2D& goal, double radius) {
  const CheckerDubinsPath p = checker_dubins_shortest(start, goal, radius);
  return p.valid ? p.length() : kNaN;
}

double path_clearance(const GridMap& map, const Footprint& footprint, const Path& path,
                      double* first_short_at) {
  // The poses of the metric: every <= 0.1 m along each segment, with its heading, between 5 m
  // of arc length from the start and 5 m before the end.
  struct P {
    double x, y, c, s, at;
  };
  if (first_short_at) *first_short_at = kNaN;
  std::vector<P> poses;
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k)
    total += std::hypot(path[k + 1].x - path[k].x, path[k + 1].y - path[k].y);
  double at = 0.0;  // arc length at the start of segment k
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const double dx = path[k + 1].x - path[k].x, dy = path[k + 1].y - path[k].y;
    const double len = std::hypot(dx, dy);
    if (len > MetricLimits::kDegenerateSegment) {
      const int n = std::max(1, static_cast<int>(std::ceil(len / kClearanceStep - 1e-9)));
      for (int i = 0; i <= n; ++i) {
        const double t = static_cast<double>(i) / n;
        const double s = at + t * len;
        if (s < kClearanceEndSkip || s > total - kClearanceEndSkip) continue;
        poses.push_back({path[k].x + t * dx, path[k].y + t * dy, dx / len, dy / len, s});
      }
    }
    at += len;
  }
  double best = 0.0;
  for (const double m : kClearanceLadder) {
    Footprint grown = footprint;
    grown.length += 2.0 * m;
    grown.width += 2.0 * m;
    grown.rear_overhang += m;
    for (const P& p : poses)
      if (rectangle_collides(map, grown, p.x, p.y, p.c, p.s)) {
        if (first_short_at) *first_short_at = p.at;
        return best;
      }
    best = m;
  }
  return best;
}

PathEvaluation evaluate_path(const GridMap& map, const Footprint& footprint, double kappa_max,
                             const Path& path, const Pose2D& start, const Pose2D& goal) {
  validate_inputs(footprint, kappa_max, start, goal);
  PathEvaluation ev;
  const std::size_t n = path.size();
  ev.points = static_cast<int>(n);

  // --- well-formedness ---
  bool finite = true;
  for (const Pose2D& p : path) finite = finite && is_finite(p);
  ev.clearance = kNaN;
  ev.clearance_short_at = kNaN;
  if (n < 2 || !finite) {
    ev.malformed = true;
    ev.erroneous = true;
    return ev;
  }
  const std::size_t nseg = n - 1;
  std::vector<double> seg_len(nseg);
  bool any_segment = false;
  for (std::size_t k = 0; k < nseg; ++k) {
    seg_len[k] = std::hypot(path[k + 1].x - path[k].x, path[k + 1].y - path[k].y);
    any_segment = any_segment || seg_len[k] > MetricLimits::kDegenerateSegment;
  }
  if (!any_segment) {
    ev.malformed = true;
    ev.erroneous = true;
    return ev;
  }
  auto degenerate = [&](std::size_t k) { return seg_len[k] <= MetricLimits::kDegenerateSegment; };
  auto sdx = [&](std::size_t k) { return path[k + 1].x - path[k].x; };
  auto sdy = [&](std::size_t k) { return path[k + 1].y - path[k].y; };

  // --- length, coarse segments ---
  for (std::size_t k = 0; k < nseg; ++k) {
    ev.length += seg_len[k];
    ev.max_segment = std::max(ev.max_segment, seg_len[k]);
  }
  ev.coarse = ev.max_segment > MetricLimits::kCoarseSegment;

  // --- curvature kappa_i = dphi_i / |dx_i| and Menger curvature of the triples ---
  ev.interior_points = static_cast<int>(n - 2);
  ev.kappa.reserve(n - 2);
  for (std::size_t k = 0; k + 2 < n; ++k) {
    double kappa = kInf;  // undefined (duplicate point) -> erroneous
    double menger = kInf;
    if (!degenerate(k) && !degenerate(k + 1)) {
      const double ax = sdx(k), ay = sdy(k), bx = sdx(k + 1), by = sdy(k + 1);
      const double cross = ax * by - ay * bx;
      const double dphi = std::atan2(std::fabs(cross), ax * bx + ay * by);  // [0, pi]
      kappa = dphi / seg_len[k];
      const double chord = std::hypot(path[k + 2].x - path[k].x, path[k + 2].y - path[k].y);
      // 4 * area / (a b c) with area = |cross| / 2; a chord of 0 is a full reversal.
      if (chord > MetricLimits::kDegenerateSegment)
        menger = 2.0 * std::fabs(cross) / (seg_len[k] * seg_len[k + 1] * chord);
    }
    ev.kappa.push_back(kappa);
    if (kappa > kappa_max) ++ev.erroneous_points;
    if (menger > kappa_max) ++ev.menger_over_points;
    ev.max_kappa = std::max(ev.max_kappa, kappa);
    ev.max_menger = std::max(ev.max_menger, menger);
  }
  if (ev.kappa.size() >= 2) {
    ev.kappa_variation.reserve(ev.kappa.size() - 1);
    for (std::size_t k = 0; k + 1 < ev.kappa.size(); ++k)
      if (std::isfinite(ev.kappa[k]) && std::isfinite(ev.kappa[k + 1]))
        ev.kappa_variation.push_back(std::fabs(ev.kappa[k + 1] - ev.kappa[k]));
  }

  // --- reverse: segment vs the yaw at its first point, and cusps between segments ---
  // An angle above 90 deg is exactly a negative dot product.
  std::size_t prev = nseg;  // previous non-degenerate segment, none yet
  std::size_t first = nseg, last = nseg;
  for (std::size_t k = 0; k < nseg; ++k) {
    if (degenerate(k)) continue;
    if (first == nseg) first = k;
    last = k;
    const double dx = sdx(k), dy = sdy(k);
    if (dx * std::cos(path[k].yaw) + dy * std::sin(path[k].yaw) < 0.0) ev.reverse = true;
    if (prev != nseg && dx * sdx(prev) + dy * sdy(prev) < 0.0) ev.reverse = true;
    prev = k;
  }

  // --- heading and position errors ---
  ev.start_heading_err_deg = heading_error_deg(sdx(first), sdy(first), start.yaw);
  ev.goal_heading_err_deg = heading_error_deg(sdx(last), sdy(last), goal.yaw);
  ev.start_pos_err = std::hypot(path.front().x - start.x, path.front().y - start.y);
  ev.goal_pos_err = std::hypot(path.back().x - goal.x, path.back().y - goal.y);
  ev.pos_err = ev.start_pos_err > MetricLimits::kMaxPositionError ||
               ev.goal_pos_err > MetricLimits::kMaxPositionError;

  // --- collision: poses every <= 0.05 m along each segment, both ends, segment heading ---
  for (std::size_t k = 0; k < nseg && !ev.collision; ++k) {
    if (degenerate(k)) continue;
    const double len = seg_len[k];
    const double c = sdx(k) / len, s = sdy(k) / len;
    const int steps =
        std::max(1, static_cast<int>(std::ceil(len / MetricLimits::kCollisionStep - 1e-9)));
    for (int q = 0; q <= steps; ++q) {
      const double t = static_cast<double>(q) / steps;
      const double x = path[k].x + t * sdx(k), y = path[k].y + t * sdy(k);
      if (rectangle_collides(map, footprint, x, y, c, s)) {
        ev.collision = true;
        ev.first_collision_segment = static_cast<int>(k);
        break;
      }
    }
  }

  // --- length ratio against the obstacle-free Dubins distance, radius 1 / kappa_max ---
  ev.dubins_length = checker_dubins_length(start, goal, 1.0 / kappa_max);
  ev.length_ratio = ev.dubins_length > 1e-9 ? ev.length / ev.dubins_length : kNaN;

  ev.clearance_short_at = kNaN;
  if (!ev.collision) ev.clearance = path_clearance(map, footprint, path, &ev.clearance_short_at);
  ev.erroneous = ev.erroneous_points > 0 || ev.collision || ev.reverse || ev.coarse || ev.pos_err;
  return ev;
}

double quantile_sorted(const std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const double h = (static_cast<double>(v.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Stats compute_stats(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }),
      values.end());
  Stats s;
  s.n = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  // Two-pass mean / variance (numerically stable enough for millions of values).
  double sum = 0.0;
  for (double x : values) sum += x;
  s.mean = sum / static_cast<double>(s.n);
  double ss = 0.0;
  for (double x : values) ss += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(ss / static_cast<double>(s.n));
  s.min = values.front();
  s.max = values.back();
  s.p50 = quantile_sorted(values, 0.50);
  s.p90 = quantile_sorted(values, 0.90);
  s.p99 = quantile_sorted(values, 0.99);
  return s;
}

void RunAccumulator::add(const PathEvaluation* eval, double time_ms) {
  ++counts_.queries;
  time_all_.push_back(time_ms);
  if (eval == nullptr) return;
  const PathEvaluation& e = *eval;
  ++counts_.successes;
  time_ok_.push_back(time_ms);
  if (e.erroneous) ++counts_.erroneous_paths;
  if (e.malformed) {
    ++counts_.malformed_paths;
    return;
  }
  if (!e.collision && std::isfinite(e.clearance)) {
    clearance_.push_back(e.clearance);
    if (e.clearance < 0.5) ++counts_.clearance_under_half;
    if (clearance_target_ > 0 && e.clearance < clearance_target_) ++counts_.clearance_under_target;
  }
  counts_.erroneous_points += static_cast<std::size_t>(e.erroneous_points);
  counts_.total_points += static_cast<std::size_t>(e.points);
  counts_.interior_points += static_cast<std::size_t>(e.interior_points);
  counts_.menger_over_points += static_cast<std::size_t>(e.menger_over_points);
  if (e.collision) ++counts_.collision_paths;
  if (e.reverse) ++counts_.reverse_paths;
  if (e.coarse) ++counts_.coarse_paths;
  if (e.pos_err) ++counts_.pos_err_paths;
  counts_.max_kappa = std::max(counts_.max_kappa, e.max_kappa);
  curvature_variation_.insert(curvature_variation_.end(), e.kappa_variation.begin(),
                              e.kappa_variation.end());
  goal_heading_.push_back(e.goal_heading_err_deg);
  start_heading_.push_back(e.start_heading_err_deg);
  length_ratio_.push_back(e.length_ratio);  // NaN (no Dubins distance) is skipped by the stats
  path_length_.push_back(e.length);
}

RunSummary RunAccumulator::summary() const {
  RunSummary s = counts_;
  s.kappa_max = kappa_max_;
  s.valid_paths = s.successes - s.erroneous_paths;
  s.curvature_variation = compute_stats(curvature_variation_);
  s.goal_heading_err_deg = compute_stats(goal_heading_);
  s.start_heading_err_deg = compute_stats(start_heading_);
  s.length_ratio = compute_stats(length_ratio_);
  s.path_length_m = compute_stats(path_length_);
  s.time_ms = compute_stats(time_all_);
  s.time_ms_successes = compute_stats(time_ok_);
  s.clearance_m = compute_stats(clearance_);
  s.clearance_target = clearance_target_;
  return s;
}

std::string format_table1(const RunSummary& s, const std::string& label) {
  std::string out;
  auto row = [&out](const std::string& name, const std::string& value) {
    std::string line = name;
    if (line.size() < 44) line.append(44 - line.size(), ' ');
    out += line + value + "\n";
  };
  auto count_pct = [](std::size_t n, double p, const char* of) {
    return std::to_string(n) + " (" + fmt("%.1f", p) + " % of " + of + ")";
  };
  auto mean_std = [](const Stats& st, const char* f) {
    return st.n == 0 ? std::string("n/a") : fmt(f, st.mean) + " +- " + fmt(f, st.std);
  };
  out += "Path metrics (bench README definitions): " + label + "\n";
  if (s.kappa_max > 0.0) out += "kappa_max " + fmt("%.6g", s.kappa_max) + " 1/m\n";
  out += std::string(70, '-') + "\n";
  row("queries", std::to_string(s.queries));
  row("paths returned", count_pct(s.successes, pct(s.successes, s.queries), "queries"));
  row("valid paths", count_pct(s.valid_paths, pct(s.valid_paths, s.queries), "queries"));
  out += "-- Table 1 --\n";
  row("erroneous paths",
      count_pct(s.erroneous_paths, pct(s.erroneous_paths, s.successes), "returned"));
  row("erroneous points", std::to_string(s.erroneous_points) + " (" +
                              fmt("%.2f", pct(s.erroneous_points, s.total_points)) + " % of " +
                              std::to_string(s.total_points) + " points)");
  row("curvature variation [1/m]", mean_std(s.curvature_variation, "%.4f"));
  row("difference from target angle [deg]", mean_std(s.goal_heading_err_deg, "%.2f"));
  row("computation time per path [ms]", mean_std(s.time_ms, "%.2f"));
  out += "-- extra --\n";
  row("difference from start angle [deg]", mean_std(s.start_heading_err_deg, "%.2f"));
  row("paths with a footprint collision", std::to_string(s.collision_paths));
  row("paths with reverse motion", std::to_string(s.reverse_paths));
  row("paths with a segment > 1.5 m", std::to_string(s.coarse_paths));
  row("paths with position error > 0.5 m", std::to_string(s.pos_err_paths));
  row("malformed paths", std::to_string(s.malformed_paths));
  row("Menger points over kappa_max", std::to_string(s.menger_over_points) + " of " +
                                          std::to_string(s.interior_points) + " interior");
  row("max kappa [1/m]", fmt("%.4f", s.max_kappa));
  row("length ratio mean / median",
      s.length_ratio.n == 0
          ? std::string("n/a")
          : fmt("%.3f", s.length_ratio.mean) + " / " + fmt("%.3f", s.length_ratio.p50));
  row("path length mean [m]",
      s.path_length_m.n == 0 ? std::string("n/a") : fmt("%.1f", s.path_length_m.mean));
  row("time p50 / p90 / p99 / max [ms]",
      s.time_ms.n == 0 ? std::string("n/a")
                       : fmt("%.2f", s.time_ms.p50) + " / " + fmt("%.2f", s.time_ms.p90) + " / " +
                             fmt("%.2f", s.time_ms.p99) + " / " + fmt("%.2f", s.time_ms.max));
  if (s.clearance_m.n > 0) {
    row("clearance median / mean [m]",
        fmt("%.2f", s.clearance_m.p50) + " / " + fmt("%.2f", s.clearance_m.mean));
    row("paths with clearance < 0.5 m",
        count_pct(s.clearance_under_half, pct(s.clearance_under_half, s.clearance_m.n),
                  "collision-free"));
    if (s.clearance_target > 0)
      row("paths with clearance < " + fmt("%.2f", s.clearance_target) + " m (desired)",
          count_pct(s.clearance_under_target, pct(s.clearance_under_target, s.clearance_m.n),
                    "collision-free"));
  }
  row("time of successes mean / p50 [ms]",
      s.time_ms_successes.n == 0
          ? std::string("n/a")
          : fmt("%.2f", s.time_ms_successes.mean) + " / " + fmt("%.2f", s.time_ms_successes.p50));
  return out;
}

std::string summary_json(const RunSummary& s, const std::string& label) {
  std::string out = "{\n";
  auto key = [&out](const char* k, const std::string& v, bool last = false) {
    out += std::string("  \"") + k + "\": " + v + (last ? "\n" : ",\n");
  };
  auto num = [](std::size_t v) { return std::to_string(v); };
  key("label", json_string(label));
  if (s.kappa_max > 0.0) key("kappa_max", json_number(s.kappa_max));
  key("queries", num(s.queries));
  key("successes", num(s.successes));
  key("success_pct", json_number(pct(s.successes, s.queries)));
  key("erroneous_paths", num(s.erroneous_paths));
  key("erroneous_paths_pct_of_successes", json_number(pct(s.erroneous_paths, s.successes)));
  key("valid_paths", num(s.valid_paths));
  key("valid_pct_of_queries", json_number(pct(s.valid_paths, s.queries)));
  key("erroneous_points", num(s.erroneous_points));
  key("total_points", num(s.total_points));
  key("interior_points", num(s.interior_points));
  key("erroneous_points_pct", json_number(pct(s.erroneous_points, s.total_points)));
  key("menger_over_points", num(s.menger_over_points));
  key("max_kappa", json_number(s.max_kappa));
  key("curvature_variation", json_stats(s.curvature_variation));
  key("goal_heading_err_deg", json_stats(s.goal_heading_err_deg));
  key("start_heading_err_deg", json_stats(s.start_heading_err_deg));
  key("collision_paths", num(s.collision_paths));
  key("reverse_paths", num(s.reverse_paths));
  key("coarse_paths", num(s.coarse_paths));
  key("pos_err_paths", num(s.pos_err_paths));
  key("malformed_paths", num(s.malformed_paths));
  key("length_ratio", json_stats(s.length_ratio));
  key("path_length_m", json_stats(s.path_length_m));
  key("time_ms", json_stats(s.time_ms));
  key("time_ms_successes", json_stats(s.time_ms_successes));
  key("clearance_m", json_stats(s.clearance_m));
  key("clearance_under_half", num(s.clearance_under_half));
  key("clearance_target", json_number(s.clearance_target));
  key("clearance_under_target", num(s.clearance_under_target), true);
  return out + "}\n";
}

}  // namespace ffrs
