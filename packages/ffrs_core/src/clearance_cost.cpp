#include "ffrs_core/clearance_cost.hpp"

#include <algorithm>
#include <cmath>

namespace ffrs {

double clearance_penalty(double c, double desired, double weight, double tight,
                         double tight_weight) {
  if (!(desired > 0.0)) return 0.0;
  c = std::max(c, 0.0);
  double p = 0.0;
  if (weight > 0.0 && c < desired) {
    const double r = (desired - c) / desired;
    p += weight * r * r;
  }
  tight = std::min(tight, desired);  // the band lies within the desired one
  if (tight > 0.0 && tight_weight > 0.0 && c < tight) {
    const double r = (tight - c) / tight;
    p += tight_weight * r * r;
  }
  return p;
}

ClearanceCost::ClearanceCost(std::shared_ptr<const MapContext> map, const Footprint& fp,
                             double desired, double weight, double tight, double tight_weight)
    : map_(std::move(map)), desired_(std::max(0.0, desired)), weight_(std::max(0.0, weight)) {
  if (tight > 0.0 && tight_weight > 0.0) {
    tight_ = tight;
    tight_weight_ = tight_weight;
  }
  centre_offset_ = fp.center_offset();
  half_len_ = 0.5 * fp.length;
  half_wid_ = 0.5 * fp.width;
  circ_r_ = 0.5 * std::hypot(fp.length, fp.width);
  const double x0 = -fp.rear_overhang, x1 = fp.length - fp.rear_overhang;
  const double y0 = -0.5 * fp.width, y1 = 0.5 * fp.width;
  // Corners and points at most 1 m apart along each side.
  const int nl = std::max(1, static_cast<int>(std::ceil(fp.length)));
  const int nw = std::max(1, static_cast<int>(std::ceil(fp.width)));
  for (int k = 0; k < nl; ++k) {
    const double x = x0 + (x1 - x0) * k / nl;
    outline_.push_back({x, y0});
    outline_.push_back({x1 - (x1 - x0) * k / nl, y1});
  }
  for (int k = 0; k < nw; ++k) {
    outline_.push_back({x1, y0 + (y1 - y0) * k / nw});
    outline_.push_back({x0, y1 - (y1 - y0) * k / nw});
  }
}

double ClearanceCost::clearance(double x, double y, double c, double s) const {
  const GridMap& g = map_->grid;
  const double h = 0.5 * g.resolution();
  // A cell square's half extent along either rectangle axis.
  const double hp = h * (std::abs(c) + std::abs(s));
  const double cx = x + centre_offset_ * c, cy = y + centre_offset_ * s;
  double best = 1e9;
  for (const Point2& q : outline_) {
    const double px = x + c * q.x - s * q.y;
    const double py = y + s * q.x + c * q.y;
    // The blocked cell nearest to the sample's cell (within about 0.7 cells of the one nearest
    // to the sample itself).
    const int i = std::clamp(g.cell_x(px), 0, g.width() - 1);
    const int j = std::clamp(g.cell_y(py), 0, g.height() - 1);
    const Point2 o = map_->distance.nearest_obstacle(i, j);
    // The margin by which the rectangle could grow on every side before it meets the cell (the
    // clearance metric grows the rectangle, so this is its notion of distance).
    const double u = std::abs((o.x - cx) * c + (o.y - cy) * s) - half_len_ - hp;
    const double v = std::abs(-(o.x - cx) * s + (o.y - cy) * c) - half_wid_ - hp;
    best = std::min(best, std::max(u, v));
  }
  return std::max(best, 0.0);
}

double ClearanceCost::penalty_of(double clearance) const {
  if (!enabled() || clearance >= desired_) return 0.0;
  return clearance_penalty(clearance, desired_, weight_, tight_, tight_weight_);
}

double ClearanceCost::penalty(double x, double y, double c, double s) const {
  if (!enabled()) return 0.0;
  // Far from obstacles: the rectangle's circumscribed circle is clear by the desired clearance
  // (the cell value counts from the cell centre, up to 0.71 cells from the rectangle's centre, to
  // the nearest blocked cell's centre, half a cell from its edge). A shortcut, not a bound: a
  // cell just beyond the grown rectangle's corner can be missed, where the cost would be small.
  const GridMap& g = map_->grid;
  const double cx = x + centre_offset_ * c, cy = y + centre_offset_ * s;
  const double room =
      map_->distance.distance(g.cell_x(cx), g.cell_y(cy)) - 1.21 * g.resolution() - circ_r_;
  if (room >= desired_) return 0.0;
  return penalty_of(clearance(x, y, c, s));
}

}  // namespace ffrs
