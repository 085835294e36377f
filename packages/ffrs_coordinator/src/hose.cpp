#include "ffrs_coordinator/hose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "ffrs_coordinator/geometry.hpp"
#include "ffrs_core/polyline.hpp"

namespace ffrs::coordinator {

Point2 coupling_point(const Footprint& shooter, const Pose2D& pose) {
  return {pose.x - shooter.rear_overhang * std::cos(pose.yaw),
          pose.y - shooter.rear_overhang * std::sin(pose.yaw)};
}

bool polyline_curvature(const Path& p, double* max_kappa, double* max_menger) {
  // The core's definitions (ffrs_core/polyline.hpp): a degenerate segment is +infinity in both.
  double mk = 0.0, mm = 0.0;
  for (double k : discrete_curvature(p)) mk = std::max(mk, k);
  for (double k : menger_curvature(p)) mm = std::max(mm, k);
  bool ok = true;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y) < kDegenerateSegment) ok = false;
  if (!ok) mk = mm = std::numeric_limits<double>::infinity();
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

namespace {

/// The connection from the coupling to one touchdown point p on the track: a straight part
/// from the coupling to the tangent point t, then an arc of the bend radius to p.
struct ConnectionArc {
  Point2 p{};                                 ///< [m] touchdown point
  Point2 o{};                                 ///< [m] centre of the arc
  double phi_t = 0.0;                         ///< [rad] angle of the tangent point on the circle
  double turn = 0.0;                          ///< [rad] arc from t to p
  double sx = 0.0, sy = 0.0, straight = 0.0;  ///< [m] coupling -> t and its length
  double dep = 0.0;  ///< [rad] direction in which the hose leaves the coupling
};

/// The connections of one lay_hose call; counts every rejected candidate in the LaidHose.
class HoseConnector {
 public:
  HoseConnector(const Pose2D& shooter_pose, const Footprint& shooter, const Path& rollback,
                const GridMap& map, const HoseParams& hp, LaidHose* h)
      : rollback_(rollback),
        n_(rollback.size()),
        map_(map),
        hp_(hp),
        radius_(1.0 / ((1.0 - hp.arc_margin) * hp.kappa_max)),
        body_(footprint_rect(shooter, shooter_pose)),
        back_{-std::cos(shooter_pose.yaw), -std::sin(shooter_pose.yaw)},
        c_(h->coupling),
        h_(*h) {}

  /// Builds and checks the connection to track point k on one side (+1 left, -1 right).
  bool connect(std::size_t k, int side, double max_turn, Connection* out) {
    ConnectionArc a;
    if (!tangent_arc(k, side, max_turn, &a)) return false;
    Path pts = sample(a, side);
    if (pts.empty()) return false;  // the coupling is on the track itself
    if (!clear(pts, a.p)) return false;
    if (crosses_track(pts, k, a.p)) return false;
    out->pts = std::move(pts);
    out->straight = a.straight;
    out->turn = a.turn;
    out->length = 0.0;
    for (std::size_t m = 0; m < out->pts.size(); ++m) {
      const Point2 q = m + 1 < out->pts.size() ? Point2{out->pts[m + 1].x, out->pts[m + 1].y} : a.p;
      out->length += std::hypot(q.x - out->pts[m].x, q.y - out->pts[m].y);
    }
    out->side = a.turn > 0 ? side : 0;
    return true;
  }

 private:
  /// The circle through p tangent to the track on `side`, its tangent from the coupling and
  /// the checks of the shape: possible, not turning too far, leaving the coupling backwards,
  /// a straight part not too long.
  bool tangent_arc(std::size_t k, int side, double max_turn, ConnectionArc* a) {
    const Point2 p{rollback_[k].x, rollback_[k].y};
    const std::size_t j = k + 1 < n_ ? k : k - 1;  // track direction at p: segment j -> j + 1
    const double yaw =
        std::atan2(rollback_[j + 1].y - rollback_[j].y, rollback_[j + 1].x - rollback_[j].x);
    // Circle through p tangent to the track, on the given side.
    const Point2 o{p.x - side * radius_ * std::sin(yaw), p.y + side * radius_ * std::cos(yaw)};
    const double vx = o.x - c_.x, vy = o.y - c_.y, dist = std::hypot(vx, vy);
    if (dist <= radius_ + 1e-9) {
      ++h_.rejected_geometry;
      return false;
    }
    const double alpha = std::atan2(vy, vx), beta = std::acos(-radius_ / dist);
    const double phi_t = side > 0 ? alpha - beta : alpha + beta;    // tangent point on the circle
    const double phi_k = side > 0 ? yaw - kPi / 2 : yaw + kPi / 2;  // p on the circle
    double turn = side > 0 ? mod2pi(phi_k - phi_t) : mod2pi(phi_t - phi_k);
    if (turn > kTwoPi - 1e-9) turn = 0.0;
    // An arc shorter than one piece is a bend at one point, judged by the curvature check.
    if (turn > max_turn && radius_ * turn > hp_.max_piece) {
      ++h_.rejected_geometry;
      return false;
    }
    const Point2 t{o.x + radius_ * std::cos(phi_t), o.y + radius_ * std::sin(phi_t)};
    const double sx = t.x - c_.x, sy = t.y - c_.y, straight = std::hypot(sx, sy);
    // Direction in which the hose leaves the coupling: the straight part, or the arc's start.
    const double dep = straight > 1e-6 ? std::atan2(sy, sx) : phi_t + side * kPi / 2;
    const double off =
        std::acos(std::clamp(std::cos(dep) * back_.x + std::sin(dep) * back_.y, -1.0, 1.0));
    if (off > hp_.coupling_max_angle) {
      ++h_.rejected_angle;
      return false;
    }
    if (straight > hp_.max_straight) {
      ++h_.rejected_far;
      return false;
    }
    *a = {p, o, phi_t, turn, sx, sy, straight, dep};
    return true;
  }

  /// Straight pieces from the coupling to t, then the arc up to (excluding) p.
  Path sample(const ConnectionArc& a, int side) const {
    Path pts;
    const int ns = a.straight > 1e-6
                       ? std::max(1, static_cast<int>(std::ceil(a.straight / hp_.max_piece - 1e-9)))
                       : 0;
    for (int m = 0; m < ns; ++m) {
      const double u = static_cast<double>(m) / ns;
      pts.push_back({c_.x + u * a.sx, c_.y + u * a.sy, a.dep});
    }
    const double arc_len = radius_ * a.turn;
    const int na = arc_len > 1e-6
                       ? std::max(1, static_cast<int>(std::ceil(arc_len / hp_.max_piece - 1e-9)))
                       : 0;
    for (int m = 0; m < na; ++m) {
      // Travel on a left (CCW) circle increases the angle; on a right (CW) circle decreases it.
      const double ang = side > 0 ? a.phi_t + a.turn * m / na : a.phi_t - a.turn * m / na;
      pts.push_back(
          {a.o.x + radius_ * std::cos(ang), a.o.y + radius_ * std::sin(ang), ang + side * kPi / 2});
    }
    return pts;
  }

  /// Every connection piece (pts, then p) on free cells, outside the shooter's body.
  bool clear(const Path& pts, Point2 p) {
    Point2 prev{pts[0].x, pts[0].y};
    for (std::size_t m = 1; m <= pts.size(); ++m) {
      const Point2 q = m < pts.size() ? Point2{pts[m].x, pts[m].y} : p;
      if (!line_free(map_, prev, q, hp_.collision_step)) {
        ++h_.rejected_collision;
        return false;
      }
      const double len = std::hypot(q.x - prev.x, q.y - prev.y);
      const int ns2 = std::max(1, static_cast<int>(std::ceil(len / hp_.collision_step)));
      for (int i = 1; i <= ns2; ++i) {
        const double u = static_cast<double>(i) / ns2;
        const Point2 z{prev.x + u * (q.x - prev.x), prev.y + u * (q.y - prev.y)};
        // Points behind the rear-edge plane cannot be in the rectangle; the coupling and points
        // on the rear edge itself may touch it.
        if (rect_contains(body_, z) && (z.x - c_.x) * back_.x + (z.y - c_.y) * back_.y < 1e-9 &&
            std::hypot(z.x - c_.x, z.y - c_.y) > 1e-9) {
          ++h_.rejected_collision;
          return false;
        }
      }
      prev = q;
    }
    return true;
  }

  /// A crossing with the rest of the track (the last piece ends at p, where the track starts).
  bool crosses_track(const Path& pts, std::size_t k, Point2 p) {
    double x0 = c_.x, x1 = c_.x, y0 = c_.y, y1 = c_.y;
    for (const Pose2D& q : pts) {
      x0 = std::min(x0, q.x);
      x1 = std::max(x1, q.x);
      y0 = std::min(y0, q.y);
      y1 = std::max(y1, q.y);
    }
    for (std::size_t i = k; i + 1 < n_; ++i) {
      const Point2 a{rollback_[i].x, rollback_[i].y}, b{rollback_[i + 1].x, rollback_[i + 1].y};
      if (std::max(a.x, b.x) < x0 || std::min(a.x, b.x) > x1 || std::max(a.y, b.y) < y0 ||
          std::min(a.y, b.y) > y1)
        continue;
      for (std::size_t m = 0; m < pts.size(); ++m) {
        const bool last = m + 1 == pts.size();
        if (last && i == k) continue;  // they share p
        const Point2 u{pts[m].x, pts[m].y};
        const Point2 w = last ? p : Point2{pts[m + 1].x, pts[m + 1].y};
        if (segments_intersect(u, w, a, b)) {
          ++h_.rejected_crossing;
          return true;
        }
      }
    }
    return false;
  }

  const Path& rollback_;
  const std::size_t n_;
  const GridMap& map_;
  const HoseParams& hp_;
  const double radius_;      ///< [m] bend radius of the connection's arc
  const OrientedRect body_;  ///< the shooter's footprint
  const Point2 back_;        ///< unit vector straight back from the coupling
  const Point2 c_;           ///< [m] the coupling
  LaidHose& h_;
};

/// The laid hose through touchdown point k: the shorter of the two sides' connections whose
/// hose keeps the bend limit; false when neither does.
bool touchdown_at(HoseConnector& connector, const Path& rollback, std::size_t k, double max_turn,
                  double limit, LaidHose* h, Connection* best, Path* best_pts, double* mk,
                  double* mm) {
  bool found = false;
  for (int side : {+1, -1}) {
    Connection cand;
    if (!connector.connect(k, side, max_turn, &cand)) continue;
    Path pts = cand.pts;
    pts.insert(pts.end(), rollback.begin() + static_cast<std::ptrdiff_t>(k), rollback.end());
    double ck = 0.0, cm = 0.0;
    if (!polyline_curvature(pts, &ck, &cm) || std::max(ck, cm) > limit) {
      ++h->rejected_bend;
      continue;
    }
    if (!found || cand.length < best->length) {
      found = true;
      *best = std::move(cand);
      *best_pts = std::move(pts);
      *mk = ck;
      *mm = cm;
    }
  }
  return found;
}

}  // namespace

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
  const std::vector<double> s_at = arc_lengths(rollback);
  HoseConnector connector(shooter_pose, shooter, rollback, map, hp, &h);
  for (int pass = 0; pass < 2; ++pass) {
    const double max_turn = pass == 0 ? hp.max_arc_turn : hp.max_arc_turn_wide;
    if (pass == 1 && !(max_turn > hp.max_arc_turn)) break;
    h.rejected_angle = h.rejected_geometry = h.rejected_far = 0;
    h.rejected_bend = h.rejected_collision = h.rejected_crossing = 0;
    for (std::size_t k = 1; k < n; ++k) {
      if (s_at[k] > hp.max_drag) break;
      Connection best;
      Path best_pts;
      double mk = 0.0, mm = 0.0;
      if (!touchdown_at(connector, rollback, k, max_turn, limit, &h, &best, &best_pts, &mk, &mm))
        continue;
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
