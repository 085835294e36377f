#include "ffrs_coordinator/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ffrs_io/curvature.hpp"

namespace ffrs::coordinator {

OrientedRect footprint_rect(const Footprint& f, const Pose2D& pose, double inflation) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double off = f.center_offset();
  OrientedRect r;
  r.center = {pose.x + off * c, pose.y + off * s};
  r.yaw = pose.yaw;
  r.half_length = 0.5 * f.length + inflation;
  r.half_width = 0.5 * f.width + inflation;
  return r;
}

std::vector<Point2> corners(const OrientedRect& r) {
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  const double lx = r.half_length * c, ly = r.half_length * s;
  const double wx = -r.half_width * s, wy = r.half_width * c;
  return {{r.center.x + lx - wx, r.center.y + ly - wy},
          {r.center.x + lx + wx, r.center.y + ly + wy},
          {r.center.x - lx + wx, r.center.y - ly + wy},
          {r.center.x - lx - wx, r.center.y - ly - wy}};
}

namespace {

// Half extent of the rectangle projected on the unit axis (ax, ay).
double projected_radius(const OrientedRect& r, double ax, double ay) {
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  return r.half_length * std::abs(c * ax + s * ay) + r.half_width * std::abs(-s * ax + c * ay);
}

}  // namespace

double rect_separation(const OrientedRect& a, const OrientedRect& b) {
  const double dx = b.center.x - a.center.x, dy = b.center.y - a.center.y;
  double best = -std::numeric_limits<double>::infinity();
  for (const OrientedRect* r : {&a, &b}) {
    const double c = std::cos(r->yaw), s = std::sin(r->yaw);
    const double axes[2][2] = {{c, s}, {-s, c}};
    for (const auto& ax : axes) {
      const double dist = std::abs(dx * ax[0] + dy * ax[1]);
      const double gap =
          dist - projected_radius(a, ax[0], ax[1]) - projected_radius(b, ax[0], ax[1]);
      best = std::max(best, gap);
    }
  }
  return best;
}

bool rects_overlap(const OrientedRect& a, const OrientedRect& b) {
  return rect_separation(a, b) <= 0.0;
}

bool rect_contains(const OrientedRect& r, Point2 p) {
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  const double dx = p.x - r.center.x, dy = p.y - r.center.y;
  return std::abs(dx * c + dy * s) <= r.half_length && std::abs(-dx * s + dy * c) <= r.half_width;
}

std::vector<double> arc_lengths(const Path& path) { return io::cumulative_arc_length(path); }

double path_length(const Path& path) { return path.empty() ? 0.0 : arc_lengths(path).back(); }

std::size_t index_at_or_before(const std::vector<double>& s_at, double s) {
  if (s_at.empty() || s < 0) return 0;
  auto it = std::upper_bound(s_at.begin(), s_at.end(), s + 1e-9);
  return it == s_at.begin() ? 0 : static_cast<std::size_t>(it - s_at.begin()) - 1;
}

Pose2D pose_at(const Path& path, const std::vector<double>& s_at, double s, std::size_t* hint) {
  if (path.empty()) return {};
  if (path.size() == 1 || s <= 0.0) return path.front();
  if (s >= s_at.back()) return path.back();
  std::size_t i = hint ? std::min(*hint, path.size() - 2) : 0;
  if (!hint || s_at[i] > s) i = std::min(index_at_or_before(s_at, s), path.size() - 2);
  while (i + 2 < path.size() && s_at[i + 1] <= s) ++i;
  if (hint) *hint = i;
  const double len = s_at[i + 1] - s_at[i];
  if (s - s_at[i] <= 1e-12 || len <= 1e-12) return path[i];
  const double u = (s - s_at[i]) / len;
  const Pose2D& a = path[i];
  const Pose2D& b = path[i + 1];
  return {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), std::atan2(b.y - a.y, b.x - a.x)};
}

void mark_rect(const GridMap& map, const OrientedRect& rect, std::vector<std::uint8_t>* cells) {
  const double res = map.resolution();
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const Point2& p : corners(rect)) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  const int i0 = std::max(0, map.cell_x(x0)), i1 = std::min(map.width() - 1, map.cell_x(x1));
  const int j0 = std::max(0, map.cell_y(y0)), j1 = std::min(map.height() - 1, map.cell_y(y1));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const Point2 c = map.cell_center(i, j);
      const OrientedRect cell{c, 0.0, 0.5 * res, 0.5 * res};
      if (rects_overlap(rect, cell)) (*cells)[map.index(i, j)] = 1;
    }
  }
}

std::optional<GridMap> block_rect(const GridMap& map, const OrientedRect& rect,
                                  std::string* error) {
  std::vector<std::uint8_t> cells = map.cells();
  mark_rect(map, rect, &cells);
  return GridMap::create(map.width(), map.height(), map.resolution(), map.origin(),
                         std::move(cells), error);
}

bool line_free(const GridMap& map, Point2 a, Point2 b, double step) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(std::ceil(len / std::max(step, 1e-3))));
  for (int k = 0; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    const double x = a.x + u * (b.x - a.x), y = a.y + u * (b.y - a.y);
    if (!map.contains(x, y) || map.blocked(map.cell_x(x), map.cell_y(y))) return false;
  }
  return true;
}

}  // namespace ffrs::coordinator
