#include "ffrs_core/collision_checker.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ffrs {

MapContext::MapContext(GridMap map) : grid(std::move(map)), distance(grid) {}

std::shared_ptr<const Traversability> MapContext::traversability(double clearance) const {
  std::lock_guard<std::mutex> lk(mu_);
  auto it = trav_.find(clearance);
  if (it != trav_.end()) return it->second;
  auto t = std::make_shared<Traversability>();
  t->clearance = clearance;
  const int w = grid.width(), h = grid.height();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  t->pass.resize(n);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      t->pass[grid.index(i, j)] = !grid.blocked(i, j) && distance.distance(i, j) >= clearance;
  t->component.assign(n, -1);
  std::vector<std::int32_t> queue;
  std::int32_t next_id = 0;
  static constexpr int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (!t->pass[seed] || t->component[seed] >= 0) continue;
    queue.clear();
    queue.push_back(static_cast<std::int32_t>(seed));
    t->component[seed] = next_id;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int idx = queue[head];
      const int i = idx % w, j = idx / w;
      for (int k = 0; k < 8; ++k) {
        const int ni = i + kDi[k], nj = j + kDj[k];
        if (ni < 0 || nj < 0 || ni >= w || nj >= h) continue;
        const int nidx = nj * w + ni;
        if (!t->pass[nidx] || t->component[nidx] >= 0) continue;
        if (k >= 4 && (!t->pass[j * w + ni] || !t->pass[nj * w + i])) continue;
        t->component[nidx] = next_id;
        queue.push_back(nidx);
      }
    }
    ++next_id;
  }
  trav_[clearance] = t;
  return t;
}

CollisionChecker::CollisionChecker(std::shared_ptr<const MapContext> map,
                                   const Footprint& footprint, double margin)
    : map_(std::move(map)), footprint_(footprint), margin_(std::max(0.0, margin)) {
  half_len_ = 0.5 * footprint_.length + margin_;
  half_wid_ = 0.5 * footprint_.width + margin_;
  center_off_ = footprint_.center_offset();
  circ_r_ = std::hypot(half_len_, half_wid_);
  corner_r_ = std::hypot(
      std::max(std::abs(center_off_ + half_len_), std::abs(center_off_ - half_len_)), half_wid_);
}

bool CollisionChecker::pose_free(const Pose2D& pose) const {
  return pose_free(pose.x, pose.y, pose.yaw);
}

bool CollisionChecker::pose_free(double x, double y, double yaw) const {
  return pose_free_cs(x, y, std::cos(yaw), std::sin(yaw));
}

bool CollisionChecker::pose_free_cs(double x, double y, double c, double s) const {
  return pose_free_clearance(x, y, c, s, nullptr);
}

CollisionChecker::CentreRoom CollisionChecker::centre_room(double x, double y, double c,
                                                           double s) const {
  const GridMap& g = map_->grid;
  CentreRoom r;
  r.cx = x + center_off_ * c;
  r.cy = y + center_off_ * s;
  const int ci = g.cell_x(r.cx);
  const int cj = g.cell_y(r.cy);
  r.inside = g.in_bounds(ci, cj) && !g.blocked(ci, cj);
  if (!r.inside) return r;
  // Lower bound of the distance from the centre to any blocked cell square: distance field at
  // the cell centre, minus the offset of the point from that centre (applied by the callers),
  // minus the half diagonal of a blocked square. The virtual border ring makes this cover
  // leaving the map too.
  const Point2 cc = g.cell_center(ci, cj);
  r.room = map_->distance.distance(ci, cj) - 0.70710678118654752 * g.resolution() - circ_r_;
  const double ox = r.cx - cc.x, oy = r.cy - cc.y;
  r.off2 = ox * ox + oy * oy;
  return r;
}

bool CollisionChecker::pose_free_clearance(double x, double y, double c, double s,
                                           double* clearance) const {
  if (clearance) *clearance = 0.0;
  const CentreRoom r = centre_room(x, y, c, s);
  if (!r.inside) return false;
  if (r.room > 0.0 && r.off2 < r.room * r.room) {
    if (clearance) *clearance = r.room - std::sqrt(r.off2);
    return true;
  }
  return exact_free(r.cx, r.cy, c, s);
}

double CollisionChecker::clearance_bound(double x, double y, double c, double s) const {
  const CentreRoom r = centre_room(x, y, c, s);
  return r.inside ? r.room - std::sqrt(r.off2) : 0.0;
}

bool CollisionChecker::exact_free(double cx, double cy, double c, double s) const {
  const GridMap& g = map_->grid;
  const double res = g.resolution();
  const double h = 0.5 * res;
  const double ac = std::abs(c), as = std::abs(s);
  const double ex = half_len_ * ac + half_wid_ * as;  // bounding-box half extents
  const double ey = half_len_ * as + half_wid_ * ac;
  const Point2 o = g.origin();
  // Leaving the map rectangle is a collision.
  if (cx - ex < o.x || cy - ey < o.y || cx + ex > o.x + g.size_x() || cy + ey > o.y + g.size_y())
    return false;
  const int i0 = std::max(0, g.cell_x(cx - ex));
  const int i1 = std::min(g.width() - 1, g.cell_x(cx + ex));
  const int j0 = std::max(0, g.cell_y(cy - ey));
  const int j1 = std::min(g.height() - 1, g.cell_y(cy + ey));
  // Separating axes: x, y (cell), u = (c, s), v = (-s, c) (rectangle).
  const double box_u = h * (ac + as);  // projection radius of a cell square on u and on v
  for (int j = j0; j <= j1; ++j) {
    const double qy = o.y + (j + 0.5) * res;
    const double dy = cy - qy;
    if (std::abs(dy) > h + ey) continue;
    const std::uint8_t* row = g.cells().data() + g.index(0, j);
    for (int i = i0; i <= i1; ++i) {
      if (!row[i]) continue;
      const double qx = o.x + (i + 0.5) * res;
      const double dx = cx - qx;
      if (std::abs(dx) > h + ex) continue;
      if (std::abs(dx * c + dy * s) > half_len_ + box_u) continue;
      if (std::abs(-dx * s + dy * c) > half_wid_ + box_u) continue;
      return false;
    }
  }
  return true;
}

bool CollisionChecker::segment_free(Point2 a, Point2 b, double step) const {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len = std::hypot(dx, dy);
  if (len <= 0.0) return pose_free(a.x, a.y, 0.0) && pose_free(a.x, a.y, kPi / 2);
  const double yaw = std::atan2(dy, dx);
  const int n = std::max(1, static_cast<int>(std::ceil(len / std::max(step, 1e-3))));
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    if (!pose_free(a.x + t * dx, a.y + t * dy, yaw)) return false;
  }
  return true;
}

double CollisionChecker::obstacle_distance(double x, double y, Point2* nearest) const {
  const GridMap& g = map_->grid;
  int i = std::clamp(g.cell_x(x), 0, g.width() - 1);
  int j = std::clamp(g.cell_y(y), 0, g.height() - 1);
  const Point2 o = map_->distance.nearest_obstacle(i, j);
  if (nearest) *nearest = o;
  return std::hypot(x - o.x, y - o.y);
}

}  // namespace ffrs
