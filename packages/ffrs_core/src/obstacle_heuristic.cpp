#include "ffrs_core/obstacle_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "ffrs_core/clearance_cost.hpp"

namespace ffrs {
namespace {
constexpr double kSqrt2 = 1.41421356237309505;
}

ObstacleHeuristic::ObstacleHeuristic(std::shared_ptr<const MapContext> map, double clearance,
                                     double cell)
    : map_(std::move(map)) {
  const GridMap& g = map_->grid;
  trav_ = map_->traversability(clearance);
  if (std::isfinite(cell) && cell > g.resolution())
    f_ = std::clamp(static_cast<int>(std::floor(cell / g.resolution() + 1e-9)), 1, 64);
  w_ = (g.width() + f_ - 1) / f_;
  h_ = (g.height() + f_ - 1) / f_;
  res_ = f_ * g.resolution();
  const std::size_t n = static_cast<std::size_t>(w_) * h_;
  if (f_ == 1) {
    pass_ = trav_->pass.data();  // shared with the map context, which trav_ keeps alive
  } else {
    own_pass_.assign(n, 0);
    for (int j = 0; j < g.height(); ++j)
      for (int i = 0; i < g.width(); ++i)
        if (trav_->pass[g.index(i, j)])
          own_pass_[static_cast<std::size_t>(j / f_) * w_ + i / f_] = 1;
    pass_ = own_pass_.data();
  }
  cells_.assign(n, Cell{});
}

void ObstacleHeuristic::set_clearance_cost(double desired, double weight, double lateral,
                                           double end_zone, double tight, double tight_weight) {
  zoned_.clear();
  penalty_.clear();
  end_zone_ = end_zone;
  if (!(desired > 0 && (weight > 0 || (tight > 0 && tight_weight > 0)))) return;
  const GridMap& g = map_->grid;
  penalty_.assign(static_cast<std::size_t>(w_) * h_, std::numeric_limits<float>::infinity());
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) {
      const double c = std::max(0.0, map_->distance.distance(i, j) - lateral);
      float& b = penalty_[static_cast<std::size_t>(j / f_) * w_ + i / f_];
      // A block: its best cell.
      b = std::min(b,
                   static_cast<float>(clearance_penalty(c, desired, weight, tight, tight_weight)));
    }
}

void ObstacleHeuristic::restore_zones() {
  for (const auto& [idx, pen] : zoned_) penalty_[idx] = pen;
  zoned_.clear();
}

void ObstacleHeuristic::clear_zone(Point2 centre) {
  // The blocks whose centre lies within end_zone_ of the centre (strictly).
  const double z2 = end_zone_ * end_zone_;
  const Point2 o = map_->grid.origin();
  const double fi = std::floor((centre.x - o.x) / res_), fj = std::floor((centre.y - o.y) / res_);
  const double limit = 1 << 28;
  if (!(std::abs(fi) < limit && std::abs(fj) < limit)) return;  // also NaN
  const int ci = static_cast<int>(fi), cj = static_cast<int>(fj);
  const int reach = static_cast<int>(std::min(std::ceil(end_zone_ / res_), limit)) + 1;
  for (int j = std::max(0, cj - reach); j <= std::min(h_ - 1, cj + reach); ++j)
    for (int i = std::max(0, ci - reach); i <= std::min(w_ - 1, ci + reach); ++i) {
      const double x = o.x + (i + 0.5) * res_, y = o.y + (j + 0.5) * res_;
      if ((x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y) >= z2) continue;
      const std::int32_t idx = j * w_ + i;
      if (penalty_[idx] == 0.0f) continue;
      zoned_.emplace_back(idx, penalty_[idx]);
      penalty_[idx] = 0.0f;
    }
}

void ObstacleHeuristic::reset(Point2 goal, Point2 start) {
  restore_zones();
  charging_ = charged_ && !penalty_.empty();
  if (charging_ && end_zone_ > 0) {
    clear_zone(start);
    clear_zone(goal);
  }
  ++gen_;
  if (gen_ > kGenMask) {  // wrapped: invalidate everything once every 2^31 goals
    for (Cell& c : cells_) c.stamp = 0;
    gen_ = 1;
  }
  open_.clear();
  settled_ = 0;
  start_i_ = std::clamp(cell_x(start.x), 0, w_ - 1);
  start_j_ = std::clamp(cell_y(start.y), 0, h_ - 1);
  const int gi = cell_x(goal.x), gj = cell_y(goal.y);
  goal_valid_ = gi >= 0 && gj >= 0 && gi < w_ && gj < h_;
  if (!goal_valid_) return;
  const int idx = gj * w_ + gi;
  cells_[idx] = {0.0f, gen_};
  open_.push(0.0f, idx);
}

void ObstacleHeuristic::RadixQueue::clear() {
  for (auto& b : buckets_) b.clear();
  last_ = 0;
  size_ = 0;
}

int ObstacleHeuristic::RadixQueue::bucket_of(std::uint32_t key, std::uint32_t last) {
  const std::uint32_t d = key ^ last;
  return d == 0 ? 0 : 32 - __builtin_clz(d);
}

void ObstacleHeuristic::RadixQueue::push(float f, std::int32_t idx) {
  std::uint32_t key;
  std::memcpy(&key, &f, sizeof key);
  // Rounding of the float sums can put a key an ulp below the last pop: it is due now.
  key = std::max(key, last_);
  buckets_[bucket_of(key, last_)].push_back({key, idx});
  ++size_;
}

std::int32_t ObstacleHeuristic::RadixQueue::pop() {
  if (buckets_[0].empty()) {
    int b = 1;
    while (buckets_[b].empty()) ++b;
    std::vector<Item>& from = buckets_[b];
    std::uint32_t least = from.front().key;
    for (const Item& it : from) least = std::min(least, it.key);
    last_ = least;
    for (const Item& it : from) buckets_[bucket_of(it.key, last_)].push_back(it);
    // Its items moved to lower buckets: a large bucket gives its storage back, so that the
    // buckets together hold about what is open, not each its own high-water mark.
    if (from.capacity() > kKeepItems)
      std::vector<Item>().swap(from);
    else
      from.clear();
  }
  const std::int32_t idx = buckets_[0].back().idx;
  buckets_[0].pop_back();
  --size_;
  return idx;
}

double ObstacleHeuristic::settle(int target) {
  auto octile = [this](int ci, int cj) {
    const int dx = std::abs(ci - start_i_), dy = std::abs(cj - start_j_);
    return res_ * (std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy));
  };
  static constexpr int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float straight = static_cast<float>(res_), diagonal = static_cast<float>(kSqrt2 * res_);
  const float* pen = charging_ ? penalty_.data() : nullptr;
  while (!open_.empty()) {
    const int idx = open_.pop();
    if (cells_[idx].stamp == (gen_ | kClosed)) continue;
    cells_[idx].stamp = gen_ | kClosed;
    ++settled_;
    const int i = idx % w_, j = idx / w_;
    const float gi = cells_[idx].g;
    const float pi = pen ? pen[idx] : 0.0f;
    for (int k = 0; k < 8; ++k) {
      const int ni = i + kDi[k], nj = j + kDj[k];
      if (ni < 0 || nj < 0 || ni >= w_ || nj >= h_) continue;
      const int nidx = nj * w_ + ni;
      if (!traversable(nidx)) continue;
      if (k >= 4 && (!traversable(j * w_ + ni) || !traversable(nj * w_ + i))) continue;
      float step = k < 4 ? straight : diagonal;
      if (pen) step *= 1.0f + 0.5f * (pi + pen[nidx]);
      const float ng = gi + step;
      Cell& nc = cells_[nidx];
      if ((nc.stamp & kGenMask) != gen_) {
        nc.stamp = gen_;
      } else if ((nc.stamp & kClosed) || nc.g <= ng) {
        continue;
      }
      nc.g = ng;
      open_.push(static_cast<float>(ng + octile(ni, nj)), nidx);
    }
    if (idx == target) return gi;
  }
  return kUnreachable;
}

int ObstacleHeuristic::cell_x(double x) const {
  const int i = map_->grid.cell_x(x);
  return i >= 0 ? i / f_ : -1;
}

int ObstacleHeuristic::cell_y(double y) const {
  const int j = map_->grid.cell_y(y);
  return j >= 0 ? j / f_ : -1;
}

std::int32_t ObstacleHeuristic::component_near(double x, double y) const {
  const GridMap& g = map_->grid;
  const int i = g.cell_x(x), j = g.cell_y(y);
  if (!g.in_bounds(i, j)) return -1;
  const auto& pass = trav_->pass;
  const auto& comp = trav_->component;
  if (pass[g.index(i, j)]) return comp[g.index(i, j)];
  for (int dj = -2; dj <= 2; ++dj)
    for (int di = -2; di <= 2; ++di)
      if (g.in_bounds(i + di, j + dj) && pass[g.index(i + di, j + dj)])
        return comp[g.index(i + di, j + dj)];
  return -1;
}

bool ObstacleHeuristic::connected(double ax, double ay, double bx, double by) const {
  const std::int32_t a = component_near(ax, ay), b = component_near(bx, by);
  // Cells with no traversable neighbour cannot be judged here: let the search decide.
  return a < 0 || b < 0 || a == b;
}

double ObstacleHeuristic::cost(double x, double y) {
  if (!goal_valid_) return kUnreachable;
  const int i = cell_x(x), j = cell_y(y);
  auto inside = [this](int ci, int cj) { return ci >= 0 && cj >= 0 && ci < w_ && cj < h_; };
  if (!inside(i, j)) return kUnreachable;
  const int idx = j * w_ + i;
  auto value = [this](int id) -> double {
    if (cells_[id].stamp == (gen_ | kClosed)) return cells_[id].g;
    return settle(id);
  };
  if (traversable(idx)) return value(idx);
  if (cells_[idx].stamp == (gen_ | kClosed)) return cells_[idx].g;  // the goal cell itself
  double best = kUnreachable;
  for (int dj = -2; dj <= 2; ++dj) {
    for (int di = -2; di <= 2; ++di) {
      const int ni = i + di, nj = j + dj;
      if (!inside(ni, nj)) continue;
      const int nidx = nj * w_ + ni;
      if (!traversable(nidx)) continue;
      best = std::min(best, value(nidx) + res_ * std::hypot(di, dj));
    }
  }
  return best;
}

}  // namespace ffrs
