#include "ffrs_core/validation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ffrs {

void assign_yaws(Path* path, double start_yaw, double goal_yaw) {
  Path& p = *path;
  const std::size_t n = p.size();
  if (n == 0) return;
  p.front().yaw = normalize_angle(start_yaw);
  p.back().yaw = normalize_angle(goal_yaw);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double ax = p[i].x - p[i - 1].x, ay = p[i].y - p[i - 1].y;
    const double bx = p[i + 1].x - p[i].x, by = p[i + 1].y - p[i].y;
    const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
    if (la <= 0 || lb <= 0) continue;
    p[i].yaw = std::atan2(ay / la + by / lb, ax / la + bx / lb);
  }
}

ValidationReport validate_path(const Path& path, const Pose2D& start, const Pose2D& goal,
                               const CollisionChecker& checker, const ValidationParams& vp) {
  ValidationReport r;
  auto fail = [&r](const std::string& why) {
    if (r.reason.empty()) r.reason = why;
  };
  const std::size_t n = path.size();
  if (n < 2) {
    r.reason = "path has fewer than 2 points";
    return r;
  }
  for (const Pose2D& q : path) {
    if (!is_finite(q)) {
      r.reason = "path has a non-finite coordinate";
      return r;
    }
  }
  if (std::hypot(path.front().x - start.x, path.front().y - start.y) > vp.position_tolerance)
    fail("path does not begin at the start");
  if (std::hypot(path.back().x - goal.x, path.back().y - goal.y) > vp.position_tolerance)
    fail("path does not end at the goal");
  // Segments: spacing, reverse, collision.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double dx = path[i + 1].x - path[i].x, dy = path[i + 1].y - path[i].y;
    const double len = std::hypot(dx, dy);
    r.max_segment = std::max(r.max_segment, len);
    if (len <= 1e-9) {
      fail("path has a zero-length segment at point " + std::to_string(i));
      continue;
    }
    const double dir = std::atan2(dy, dx);
    if (std::abs(normalize_angle(dir - path[i].yaw)) > kPi / 2) {
      r.reverse = true;
      fail("segment " + std::to_string(i) + " runs against the heading (reverse motion)");
    }
    if (i + 2 < n) {
      const double ex = path[i + 2].x - path[i + 1].x, ey = path[i + 2].y - path[i + 1].y;
      if (std::abs(normalize_angle(std::atan2(ey, ex) - dir)) > kPi / 2) {
        r.reverse = true;
        fail("cusp at point " + std::to_string(i + 1));
      }
    }
    if (!r.collision && !checker.segment_free({path[i].x, path[i].y},
                                              {path[i + 1].x, path[i + 1].y}, vp.collision_step)) {
      r.collision = true;
      fail("footprint collides along segment " + std::to_string(i));
    }
  }
  if (r.max_segment > vp.max_spacing + 1e-9) {
    std::ostringstream os;
    os << "segment of " << r.max_segment << " m exceeds the spacing limit of " << vp.max_spacing;
    fail(os.str());
  }
  // Curvature at interior points: turning angle over the preceding segment (paper eq. 2-3) and
  // the Menger curvature of the triple.
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double ax = path[i].x - path[i - 1].x, ay = path[i].y - path[i - 1].y;
    const double bx = path[i + 1].x - path[i].x, by = path[i + 1].y - path[i].y;
    const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
    if (la <= 1e-9 || lb <= 1e-9) continue;
    const double cross = ax * by - ay * bx;
    const double dphi = std::atan2(std::abs(cross), ax * bx + ay * by);
    const double k = dphi / la;
    const double cx = path[i + 1].x - path[i - 1].x, cy = path[i + 1].y - path[i - 1].y;
    const double lc = std::hypot(cx, cy);
    const double menger = lc > 0 ? 2.0 * std::abs(cross) / (la * lb * lc) : 1e9;
    r.max_kappa = std::max(r.max_kappa, k);
    r.max_menger = std::max(r.max_menger, menger);
    if (k > vp.kappa_max || menger > vp.kappa_max) ++r.over_kappa_points;
  }
  if (r.over_kappa_points > 0) {
    std::ostringstream os;
    os << r.over_kappa_points << " points exceed the maximum curvature " << vp.kappa_max << " (max "
       << std::max(r.max_kappa, r.max_menger) << ")";
    fail(os.str());
  }
  r.start_heading_error = std::abs(
      normalize_angle(std::atan2(path[1].y - path[0].y, path[1].x - path[0].x) - start.yaw));
  r.goal_heading_error = std::abs(normalize_angle(
      std::atan2(path[n - 1].y - path[n - 2].y, path[n - 1].x - path[n - 2].x) - goal.yaw));
  if (r.start_heading_error > vp.max_heading_error)
    fail("first segment deviates from the start heading by " +
         std::to_string(r.start_heading_error * 180.0 / kPi) + " deg");
  if (r.goal_heading_error > vp.max_heading_error)
    fail("last segment deviates from the goal heading by " +
         std::to_string(r.goal_heading_error * 180.0 / kPi) + " deg");
  r.ok = r.reason.empty();
  return r;
}

}  // namespace ffrs
