#include "ffrs_coordinator/hose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "ffrs_coordinator/geometry.hpp"

namespace ffrs::coordinator {

Point2 coupling_point(const Footprint& shooter, const Pose2D& pose) {
  return {pose.x - shooter.rear_overhang * std::cos(pose.yaw),
          pose.y - shooter.rear_overhang * std::sin(pose.yaw)};
}

bool polyline_curvature(const Path& p, double* max_kappa, double* max_menger) {
  double mk = 0.0, mm = 0.0;
  bool ok = true;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const double ax = p[i].x - p[i - 1].x, ay = p[i].y - p[i - 1].y;
    const double bx = p[i + 1].x - p[i].x, by = p[i + 1].y - p[i].y;
    const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
    if (la < 1e-9 || lb < 1e-9) {
      ok = false;
      mk = mm = std::numeric_limits<double>::infinity();
      break;
    }
    const double cross = ax * by - ay * bx;
    const double dphi = std::atan2(std::abs(cross), ax * bx + ay * by);
    mk = std::max(mk, dphi / la);
    const double lc = std::hypot(p[i + 1].x - p[i - 1].x, p[i + 1].y - p[i - 1].y);
    mm = std::max(mm, lc > 0 ? 2.0 * std::abs(cross) / (la * lb * lc)
                             : std::numeric_limits<double>::infinity());
  }
  if (max_kappa) *max_kappa = mk;
  if (max_menger) *max_menger = mm;
  return ok;
}

namespace {

double orient(Point2 a, Point2 b, Point2 c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool on_segment(Point2 a, Point2 b, Point2 p) {
  return std::min(a.x, b.x) - 1e-12 <= p.x && p.x <= std::max(a.x, b.x) + 1e-12 &&
         std::min(a.y, b.y) - 1e-12 <= p.y && p.y <= std::max(a.y, b.y) + 1e-12;
}

// One candidate connection from the coupling to track point k.
struct Connection {
  Path pts;  // coupling ... last point before the touchdown point
  double straight = 0.0, turn = 0.0, length = 0.0;
  int side = 0;
};

}  // namespace

bool segments_intersect(Point2 a, Point2 b, Point2 c, Point2 d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b);
  const double d3 = orient(a, b, c), d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  if (d1 == 0 && on_segment(c, d, a)) return true;
  if (d2 == 0 && on_segment(c, d, b)) return true;
  if (d3 == 0 && on_segment(a, b, c)) return true;
  if (d4 == 0 && on_segment(a, b, d)) return true;
  return false;
}

bool polyline_self_intersects(const Path& p, std::size_t* at) {
  const std::size_t n = p.size();
  if (n < 4) return false;
  // Segments bucketed in square cells; only segments sharing a cell are compared.
  double x0 = p[0].x, y0 = p[0].y;
  for (const Pose2D& q : p) {
    x0 = std::min(x0, q.x);
    y0 = std::min(y0, q.y);
  }
  const double cell = 2.0;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  auto key = [&](int i, int j) { return (static_cast<std::int64_t>(i) << 32) ^ (j & 0xffffffff); };
  for (std::size_t s = 0; s + 1 < n; ++s) {
    const Point2 a{p[s].x, p[s].y}, b{p[s + 1].x, p[s + 1].y};
    const int i0 = static_cast<int>(std::floor((std::min(a.x, b.x) - x0) / cell));
    const int i1 = static_cast<int>(std::floor((std::max(a.x, b.x) - x0) / cell));
    const int j0 = static_cast<int>(std::floor((std::min(a.y, b.y) - y0) / cell));
    const int j1 = static_cast<int>(std::floor((std::max(a.y, b.y) - y0) / cell));
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) {
        std::vector<std::size_t>& v = grid[key(i, j)];
        for (std::size_t o : v) {
          if (o + 1 >= s) continue;  // adjacent segments share a point
          if (segments_intersect({p[o].x, p[o].y}, {p[o + 1].x, p[o + 1].y}, a, b)) {
            if (at) *at = s;
            return true;
          }
        }
        v.push_back(s);
      }
    }
  }
  return false;
}

LaidHose lay_hose(const Pose2D& shooter_pose, const Footprint& shooter, const Path& rollback,
                  const GridMap& map, const HoseParams& hp) {
  LaidHose h;
  h.coupling = coupling_point(shooter, shooter_pose);
  const std::size_t n = rollback.size();
  if (n < 2) {
    h.reason = "the rollback path has fewer than 2 points";
    return h;
  }
  const double limit = hp.kappa_max * (1.0 - hp.kappa_margin);
  const double radius = 1.0 / ((1.0 - hp.arc_margin) * hp.kappa_max);
  const OrientedRect body = footprint_rect(shooter, shooter_pose);
  const Point2 back{-std::cos(shooter_pose.yaw), -std::sin(shooter_pose.yaw)};
  const Point2 c = h.coupling;
  const std::vector<double> s_at = arc_lengths(rollback);

  // Builds and checks the connection to track point k on one side (+1 left, -1 right).
  auto connect = [&](std::size_t k, int side, double max_turn, Connection* out) -> bool {
    const Point2 p{rollback[k].x, rollback[k].y};
    const std::size_t j = k + 1 < n ? k : k - 1;  // track direction at p: segment j -> j + 1
    const double yaw =
        std::atan2(rollback[j + 1].y - rollback[j].y, rollback[j + 1].x - rollback[j].x);
    // Circle through p tangent to the track, on the given side.
    const Point2 o{p.x - side * radius * std::sin(yaw), p.y + side * radius * std::cos(yaw)};
    const double vx = o.x - c.x, vy = o.y - c.y, dist = std::hypot(vx, vy);
    if (dist <= radius + 1e-9) {
      ++h.rejected_geometry;
      return false;
    }
    const double alpha = std::atan2(vy, vx), beta = std::acos(-radius / dist);
    const double phi_t = side > 0 ? alpha - beta : alpha + beta;    // tangent point on the circle
    const double phi_k = side > 0 ? yaw - kPi / 2 : yaw + kPi / 2;  // p on the circle
    double turn = side > 0 ? mod2pi(phi_k - phi_t) : mod2pi(phi_t - phi_k);
    if (turn > kTwoPi - 1e-9) turn = 0.0;
    // An arc shorter than one piece is a bend at one point, judged by the curvature check.
    if (turn > max_turn && radius * turn > hp.max_piece) {
      ++h.rejected_geometry;
      return false;
    }
    const Point2 t{o.x + radius * std::cos(phi_t), o.y + radius * std::sin(phi_t)};
    const double sx = t.x - c.x, sy = t.y - c.y, straight = std::hypot(sx, sy);
    // Direction in which the hose leaves the coupling: the straight part, or the arc's start.
    const double dep = straight > 1e-6 ? std::atan2(sy, sx) : phi_t + side * kPi / 2;
    const double off =
        std::acos(std::clamp(std::cos(dep) * back.x + std::sin(dep) * back.y, -1.0, 1.0));
    if (off > hp.coupling_max_angle) {
      ++h.rejected_angle;
      return false;
    }
    if (straight > hp.max_straight) {
      ++h.rejected_far;
      return false;
    }
    // Sample: straight pieces from the coupling to t, then the arc up to (excluding) p.
    Path pts;
    const int ns = straight > 1e-6
                       ? std::max(1, static_cast<int>(std::ceil(straight / hp.max_piece - 1e-9)))
                       : 0;
    for (int m = 0; m < ns; ++m) {
      const double u = static_cast<double>(m) / ns;
      pts.push_back({c.x + u * sx, c.y + u * sy, dep});
    }
    const double arc_len = radius * turn;
    const int na = arc_len > 1e-6
                       ? std::max(1, static_cast<int>(std::ceil(arc_len / hp.max_piece - 1e-9)))
                       : 0;
    for (int m = 0; m < na; ++m) {
      // Travel on a left (CCW) circle increases the angle; on a right (CW) circle decreases it.
      const double ang = side > 0 ? phi_t + turn * m / na : phi_t - turn * m / na;
      pts.push_back(
          {o.x + radius * std::cos(ang), o.y + radius * std::sin(ang), ang + side * kPi / 2});
    }
    if (pts.empty()) return false;  // the coupling is on the track itself
    // Collision: every connection piece on free cells, outside the shooter's body.
    Point2 prev{pts[0].x, pts[0].y};
    for (std::size_t m = 1; m <= pts.size(); ++m) {
      const Point2 q = m < pts.size() ? Point2{pts[m].x, pts[m].y} : p;
      if (!line_free(map, prev, q, hp.collision_step)) {
        ++h.rejected_collision;
        return false;
      }
      const double len = std::hypot(q.x - prev.x, q.y - prev.y);
      const int ns2 = std::max(1, static_cast<int>(std::ceil(len / hp.collision_step)));
      for (int i = 1; i <= ns2; ++i) {
        const double u = static_cast<double>(i) / ns2;
        const Point2 z{prev.x + u * (q.x - prev.x), prev.y + u * (q.y - prev.y)};
        // Points behind the rear-edge plane cannot be in the rectangle; the coupling and points
        // on the rear edge itself may touch it.
        if (rect_contains(body, z) && (z.x - c.x) * back.x + (z.y - c.y) * back.y < 1e-9 &&
            std::hypot(z.x - c.x, z.y - c.y) > 1e-9) {
          ++h.rejected_collision;
          return false;
        }
      }
      prev = q;
    }
    // No crossing with the rest of the track (the last piece ends at p, where the track starts).
    double x0 = c.x, x1 = c.x, y0 = c.y, y1 = c.y;
    for (const Pose2D& q : pts) {
      x0 = std::min(x0, q.x);
      x1 = std::max(x1, q.x);
      y0 = std::min(y0, q.y);
      y1 = std::max(y1, q.y);
    }
    for (std::size_t i = k; i + 1 < n; ++i) {
      const Point2 a{rollback[i].x, rollback[i].y}, b{rollback[i + 1].x, rollback[i + 1].y};
      if (std::max(a.x, b.x) < x0 || std::min(a.x, b.x) > x1 || std::max(a.y, b.y) < y0 ||
          std::min(a.y, b.y) > y1)
        continue;
      for (std::size_t m = 0; m < pts.size(); ++m) {
        const bool last = m + 1 == pts.size();
        if (last && i == k) continue;  // they share p
        const Point2 u{pts[m].x, pts[m].y};
        const Point2 w = last ? p : Point2{pts[m + 1].x, pts[m + 1].y};
        if (segments_intersect(u, w, a, b)) {
          ++h.rejected_crossing;
          return false;
        }
      }
    }
    out->pts = std::move(pts);
    out->straight = straight;
    out->turn = turn;
    out->length = 0.0;
    for (std::size_t m = 0; m < out->pts.size(); ++m) {
      const Point2 q = m + 1 < out->pts.size() ? Point2{out->pts[m + 1].x, out->pts[m + 1].y} : p;
      out->length += std::hypot(q.x - out->pts[m].x, q.y - out->pts[m].y);
    }
    out->side = turn > 0 ? side : 0;
    return true;
  };

  for (int pass = 0; pass < 2; ++pass) {
    const double max_turn = pass == 0 ? hp.max_arc_turn : hp.max_arc_turn_wide;
    if (pass == 1 && !(max_turn > hp.max_arc_turn)) break;
    h.rejected_angle = h.rejected_geometry = h.rejected_far = 0;
    h.rejected_bend = h.rejected_collision = h.rejected_crossing = 0;
    for (std::size_t k = 1; k < n; ++k) {
      if (s_at[k] > hp.max_drag) break;
      Connection best;
      bool found = false;
      Path best_pts;
      double mk = 0.0, mm = 0.0;
      for (int side : {+1, -1}) {
        Connection cand;
        if (!connect(k, side, max_turn, &cand)) continue;
        Path pts = cand.pts;
        pts.insert(pts.end(), rollback.begin() + static_cast<std::ptrdiff_t>(k), rollback.end());
        double ck = 0.0, cm = 0.0;
        if (!polyline_curvature(pts, &ck, &cm) || std::max(ck, cm) > limit) {
          ++h.rejected_bend;
          continue;
        }
        if (!found || cand.length < best.length) {
          found = true;
          best = std::move(cand);
          best_pts = std::move(pts);
          mk = ck;
          mm = cm;
        }
      }
      if (!found) continue;
      if (polyline_self_intersects(best_pts)) {  // a later touchdown may skip the crossing
        h.self_crossing = true;
        ++h.rejected_crossing;
        continue;
      }
      h.connection_points = best.pts.size();
      h.points = std::move(best_pts);
      h.touchdown_index = k;
      h.straight_length = best.straight;
      h.arc_turn = best.turn;
      h.arc_side = best.side;
      h.connection_length = best.length;
      h.dragged = s_at[k];
      h.length = path_length(h.points);
      h.max_kappa = mk;
      h.max_menger = mm;
      h.ok = true;
      return h;
    }
  }
  std::ostringstream os;
  os << "no touchdown point within " << hp.max_drag
     << " m of track gives a hose from the coupling with curvature <= " << hp.kappa_max
     << " 1/m (candidates rejected: " << h.rejected_angle << " not leaving backwards, "
     << h.rejected_geometry << " arc impossible or turning too far, " << h.rejected_far
     << " straight part too long, " << h.rejected_bend << " too sharp a bend, "
     << h.rejected_collision << " through an obstacle or the shooter, " << h.rejected_crossing
     << " crossing the track or the hose itself)";
  h.reason = os.str();
  return h;
}

}  // namespace ffrs::coordinator
