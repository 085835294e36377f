#include "ffrs_core/reachability_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace ffrs {

/// Open-addressing map from cell keys to a small state; keys are never erased.
class ReachabilityCertifier::CellTable {
 public:
  static constexpr std::uint8_t kAbsent = 0;
  CellTable() { reset(1u << 16); }
  void reset(std::size_t cap) {
    keys_.assign(cap, kEmpty);
    vals_.assign(cap, kAbsent);
    size_ = 0;
  }
  std::size_t size() const { return size_; }
  std::uint8_t get(std::uint64_t k) const {
    std::size_t i = slot(k);
    while (keys_[i] != kEmpty) {
      if (keys_[i] == k) return vals_[i];
      i = (i + 1) & (keys_.size() - 1);
    }
    return kAbsent;
  }
  void put(std::uint64_t k, std::uint8_t v) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    std::size_t i = slot(k);
    while (keys_[i] != kEmpty && keys_[i] != k) i = (i + 1) & (keys_.size() - 1);
    if (keys_[i] == kEmpty) ++size_;
    keys_[i] = k;
    vals_[i] = v;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::size_t slot(std::uint64_t k) const {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k) & (keys_.size() - 1);
  }
  void grow() {
    std::vector<std::uint64_t> ok = std::move(keys_);
    std::vector<std::uint8_t> ov = std::move(vals_);
    reset(ok.size() * 2);
    for (std::size_t i = 0; i < ok.size(); ++i)
      if (ok[i] != kEmpty) put(ok[i], ov[i]);
  }
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint8_t> vals_;
  std::size_t size_ = 0;
};

namespace {

constexpr std::uint8_t kVisited = 1;  // possibly free, reached by the flood
constexpr std::uint8_t kBlocked = 2;  // no collision-free pose in the cell

}  // namespace

struct ReachabilityCertifier::Flood {
  CellTable table;
  std::vector<CertificateCell> queue;
  std::vector<CertificateCell> scratch;
};

ReachabilityCertifier::ReachabilityCertifier(std::shared_ptr<const MapContext> map,
                                             const RobotModel& robot,
                                             const CertificateParams& params)
    : map_(std::move(map)), robot_(robot), p_(params) {
  p_.cell = std::max(p_.cell, 1e-3);
  p_.cell_across = p_.cell_across > 0.0 ? std::max(p_.cell_across, 1e-3) : p_.cell;
  p_.heading_bins = std::clamp(p_.heading_bins, 8, 1 << 12);
  p_.step = std::max(p_.step, 2.0 * p_.cell);
  dtheta_ = kTwoPi / p_.heading_bins;
  const Footprint& f = robot_.footprint;
  // Worst displacement of a footprint point between a pose of the cell and the cell's centre
  // pose, along and across the heading: half the cell plus half a heading cell times the
  // farthest point's distance; a hair more so that a touching eroded footprint (a collision for
  // the checker) cannot hide a free pose.
  const double far =
      std::hypot(0.5 * f.length + 0.5 * p_.cell, 0.5 * f.width + 0.5 * p_.cell_across);
  erosion_along_ = 0.5 * p_.cell + 0.5 * dtheta_ * far + 1e-6;
  erosion_ = 0.5 * p_.cell_across + 0.5 * dtheta_ * far + 1e-6;
  Footprint e = f;
  e.length = f.length - 2.0 * erosion_along_;
  e.width = f.width - 2.0 * erosion_;
  e.rear_overhang = f.rear_overhang - erosion_along_;
  if (e.length > 0.0 && e.width > 0.0) eroded_ = std::make_unique<CollisionChecker>(map_, e, 0.0);
  if (robot_.kappa_max > 0.0 && robot_.kappa_max * p_.step <= 0.5 * kPi) {
    step_fwd_ = make_boxes(+1, p_.step, p_.step, true);
    step_bwd_ = make_boxes(-1, p_.step, p_.step, true);
  }
}

std::chrono::steady_clock::time_point ReachabilityCertifier::deadline_from_now() const {
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
             std::chrono::duration<double>(p_.time_budget_s));
}

std::uint64_t ReachabilityCertifier::key(const CertificateCell& c) const {
  constexpr std::int64_t kOff = std::int64_t{1} << 25;
  return (static_cast<std::uint64_t>(c.k) << 52) | (static_cast<std::uint64_t>(c.iu + kOff) << 26) |
         static_cast<std::uint64_t>(c.iv + kOff);
}

Point2 ReachabilityCertifier::centre(const CertificateCell& c) const {
  const Point2 o = map_->grid.origin();
  const double th = c.k * dtheta_, cs = std::cos(th), sn = std::sin(th);
  const double u = (c.iu + 0.5) * p_.cell, v = (c.iv + 0.5) * p_.cell_across;
  return {o.x + cs * u - sn * v, o.y + sn * u + cs * v};
}

CertificateCell ReachabilityCertifier::cell_of(const Pose2D& pose) const {
  const Point2 o = map_->grid.origin();
  const double a = robot_.footprint.center_offset();
  const double cx = pose.x + a * std::cos(pose.yaw) - o.x;
  const double cy = pose.y + a * std::sin(pose.yaw) - o.y;
  CertificateCell c;
  int k = static_cast<int>(std::floor(mod2pi(pose.yaw) / dtheta_ + 0.5));
  c.k = ((k % p_.heading_bins) + p_.heading_bins) % p_.heading_bins;
  const double th = c.k * dtheta_, cs = std::cos(th), sn = std::sin(th);
  c.iu = static_cast<int>(std::floor((cs * cx + sn * cy) / p_.cell));
  c.iv = static_cast<int>(std::floor((-sn * cx + cs * cy) / p_.cell_across));
  return c;
}

bool ReachabilityCertifier::possibly_free(const CertificateCell& c) const {
  const Point2 m = centre(c);
  // A centre off the map: every pose of the cell has its centre within half a cell diagonal of
  // the map's edge, so a footprint at least that wide to each side leaves the map.
  if (!map_->grid.contains(m.x, m.y) &&
      0.5 * std::hypot(p_.cell, p_.cell_across) < 0.5 * robot_.footprint.width)
    return false;
  if (!eroded_) return true;  // footprint smaller than the cells: no test possible
  const double th = c.k * dtheta_;
  const double cs = std::cos(th), sn = std::sin(th);
  const double a = robot_.footprint.center_offset();
  // The eroded checker places its rectangle's centre a' = a ahead of the pose it is given
  // (length and overhang shrink by the same amount on both ends), so hand it the rear axle.
  return eroded_->pose_free_cs(m.x - a * cs, m.y - a * sn, cs, sn);
}

std::vector<ReachabilityCertifier::OffsetBox> ReachabilityCertifier::make_boxes(int dir,
                                                                                double min_len,
                                                                                double max_len,
                                                                                bool exact) const {
  const double kappa = robot_.kappa_max;
  const double a = robot_.footprint.center_offset();
  max_len = std::min(max_len, p_.step);
  min_len = std::clamp(min_len, 0.0, max_len);
  const double turn = kappa * max_len;  // largest heading change [rad], <= pi / 2
  // Variable length: offsets (f ahead, l across) of a path's rear-axle end in its start frame,
  // for lengths in [min_len, max_len]: f in [sin(kappa min) / kappa, max], |l| <= (1 - cos
  // turn) / kappa, whatever the end heading.
  const double f_lo_any = std::sin(kappa * min_len) / kappa;
  const double l_hi_any = (1.0 - std::cos(turn)) / kappa;
  std::vector<OffsetBox> boxes;
  const int span = static_cast<int>(std::ceil((turn + dtheta_) / dtheta_));
  for (int d = -span; d <= span; ++d) {
    // Heading of the neighbour minus the heading of the pose: psi in [d - 1, d + 1] cells.
    const double psi_lo = std::max(-turn, (d - 1) * dtheta_);
    const double psi_hi = std::min(turn, (d + 1) * dtheta_);
    if (psi_lo > psi_hi) continue;
    double f_lo = f_lo_any, f_hi = max_len, l_lo = -l_hi_any, l_hi = l_hi_any;
    if (exact) {
      // Length exactly max_len, end heading psi in [psi_lo, psi_hi]. Every such heading profile
      // lies between the envelopes lo(s) = max(-k s, psi_lo - k (L - s)) and
      // hi(s) = min(k s, psi_hi + k (L - s)), and |angles| <= pi / 2, so
      // l = int sin(theta) lies in [int sin(lo), int sin(hi)] (closed form), and
      // f = int cos(theta) between the integrals of cos of the largest and smallest |theta|
      // the envelopes allow (a Riemann sum with each piece bounded outward).
      const double L = max_len;
      const double s_hi = (psi_hi + kappa * L) / (2.0 * kappa);
      const double s_lo = (kappa * L - psi_lo) / (2.0 * kappa);
      l_hi = (1.0 + std::cos(psi_hi) - 2.0 * std::cos(kappa * s_hi)) / kappa;
      l_lo = -(1.0 + std::cos(psi_lo) - 2.0 * std::cos(kappa * s_lo)) / kappa;
      constexpr int kPieces = 512;
      const double ds = L / kPieces, wiggle = 0.5 * kappa * ds;
      f_lo = f_hi = 0.0;
      for (int i = 0; i < kPieces; ++i) {
        const double s = (i + 0.5) * ds;
        const double hi = std::min(kappa * s, psi_hi + kappa * (L - s));
        const double lo = std::max(-kappa * s, psi_lo - kappa * (L - s));
        const double far = std::min(0.5 * kPi, std::max(std::abs(hi), std::abs(lo)) + wiggle);
        const double near = std::max(0.0, (lo > 0.0 ? lo : (hi < 0.0 ? -hi : 0.0)) - wiggle);
        f_lo += ds * std::cos(far);
        f_hi += ds * std::cos(near);
      }
      f_lo -= 1e-9;
      f_hi = std::min(f_hi + 1e-9, L);
    }
    // Driving backwards from the pose, the same profile mirrors: rear axle at (-f, -l).
    if (dir < 0) {
      std::swap(f_lo, f_hi);
      f_lo = -f_lo;
      f_hi = -f_hi;
      std::swap(l_lo, l_hi);
      l_lo = -l_lo;
      l_hi = -l_hi;
    }
    // Offset of the neighbour's footprint centre from the pose's, in the pose's frame:
    // g = (rear-axle offset) + a (cos psi - 1, sin psi).
    const double cos_lo = std::min(std::cos(psi_lo), std::cos(psi_hi));
    const double cos_hi =
        (psi_lo <= 0.0 && psi_hi >= 0.0) ? 1.0 : std::max(std::cos(psi_lo), std::cos(psi_hi));
    const double sin_lo = std::sin(psi_lo), sin_hi = std::sin(psi_hi);
    OffsetBox b;
    b.d = d;
    b.gx_lo = f_lo + (a >= 0.0 ? a * (cos_lo - 1.0) : a * (cos_hi - 1.0));
    b.gx_hi = f_hi + (a >= 0.0 ? a * (cos_hi - 1.0) : a * (cos_lo - 1.0));
    b.gy_lo = l_lo + (a >= 0.0 ? a * sin_lo : a * sin_hi);
    b.gy_hi = l_hi + (a >= 0.0 ? a * sin_hi : a * sin_lo);
    b.g_max = std::max(std::max(std::hypot(b.gx_lo, b.gy_lo), std::hypot(b.gx_lo, b.gy_hi)),
                       std::max(std::hypot(b.gx_hi, b.gy_lo), std::hypot(b.gx_hi, b.gy_hi)));
    boxes.push_back(b);
  }
  return boxes;
}

void ReachabilityCertifier::neighbours(const CertificateCell& c, int dir, double min_len,
                                       double max_len, std::vector<CertificateCell>* out) const {
  expand(c, make_boxes(dir, min_len, max_len, false), out);
}

void ReachabilityCertifier::step_neighbours(const CertificateCell& c, int dir,
                                            std::vector<CertificateCell>* out) const {
  expand(c, dir > 0 ? step_fwd_ : step_bwd_, out);
}

void ReachabilityCertifier::expand(const CertificateCell& c, const std::vector<OffsetBox>& boxes,
                                   std::vector<CertificateCell>* out) const {
  // Cell centre relative to the map origin, in the cell's own (heading) frame.
  expand_box(c.k, (c.iu + 0.5) * p_.cell, (c.iv + 0.5) * p_.cell_across, 0.5 * p_.cell,
             0.5 * p_.cell_across, boxes, out);
}

void ReachabilityCertifier::expand_box(int k, double cu, double cv, double hu2, double hv2,
                                       const std::vector<OffsetBox>& boxes,
                                       std::vector<CertificateCell>* out) const {
  const double hu = p_.cell, hv = p_.cell_across;
  for (const OffsetBox& b : boxes) {
    // In the source frame the neighbour's centre lies in S = source centre + g-box, grown by
    // the source box (hu2 along, hv2 across) and by the pose's heading spread (half a heading
    // cell times |g|).
    const double rho = 0.5 * dtheta_ * b.g_max + 1e-9;
    const double s_ulo = cu + b.gx_lo - hu2 - rho, s_uhi = cu + b.gx_hi + hu2 + rho;
    const double s_vlo = cv + b.gy_lo - hv2 - rho, s_vhi = cv + b.gy_hi + hv2 + rho;
    // The neighbour's cells live in the frame of its own heading: rotated by -delta from the
    // source frame, delta = d * dtheta.
    const int kn = (((k + b.d) % p_.heading_bins) + p_.heading_bins) % p_.heading_bins;
    const double delta = b.d * dtheta_;
    const double dc = std::cos(delta), ds = std::sin(delta);
    // S's corners in the neighbour frame: (u', v') = Rot(-delta) (u, v).
    double ulo = std::numeric_limits<double>::infinity(), uhi = -ulo, vlo = ulo, vhi = -ulo;
    for (int corner = 0; corner < 4; ++corner) {
      const double u = (corner & 1) ? s_uhi : s_ulo, v = (corner & 2) ? s_vhi : s_vlo;
      const double un = dc * u + ds * v, vn = -ds * u + dc * v;
      ulo = std::min(ulo, un);
      uhi = std::max(uhi, un);
      vlo = std::min(vlo, vn);
      vhi = std::max(vhi, vn);
    }
    const int i0 = static_cast<int>(std::floor(ulo / hu)),
              i1 = static_cast<int>(std::floor(uhi / hu));
    const int j0 = static_cast<int>(std::floor(vlo / hv)),
              j1 = static_cast<int>(std::floor(vhi / hv));
    // Separating axes of S (the source frame): a neighbour cell's half extents there.
    const double ru = 0.5 * hu * std::abs(dc) + 0.5 * hv * std::abs(ds);
    const double rv = 0.5 * hu * std::abs(ds) + 0.5 * hv * std::abs(dc);
    for (int j = j0; j <= j1; ++j) {
      const double vn = (j + 0.5) * hv;
      for (int i = i0; i <= i1; ++i) {
        const double un = (i + 0.5) * hu;
        // Back to the source frame: (u, v) = Rot(delta) (u', v').
        const double u = dc * un - ds * vn, v = ds * un + dc * vn;
        if (u < s_ulo - ru || u > s_uhi + ru || v < s_vlo - rv || v > s_vhi + rv) continue;
        out->push_back({i, j, kn});
      }
    }
  }
}

std::vector<CertificateCell> ReachabilityCertifier::one_step_cells(const CertificateCell& end,
                                                                   int dir) const {
  std::vector<CertificateCell> cand{end};
  neighbours(end, dir, 0.0, p_.step, &cand);
  return distinct_free(cand, &end);
}

std::vector<CertificateCell> ReachabilityCertifier::distinct_free(
    const std::vector<CertificateCell>& cand, const CertificateCell* keep) const {
  std::vector<CertificateCell> out;
  CellTable seen;
  for (const CertificateCell& c : cand) {
    const std::uint64_t k = key(c);
    if (seen.get(k) != CellTable::kAbsent) continue;
    seen.put(k, kVisited);
    if ((keep && c == *keep) || possibly_free(c)) out.push_back(c);
  }
  return out;
}

std::vector<ReachabilityCertifier::EndBox> ReachabilityCertifier::end_boxes(
    const Pose2D& pose, const EndTolerance& tol) const {
  // A pose within tol whose heading lies in heading cell k (within dtheta / 2 of theta_k) has
  // its footprint centre within r + |a| dtheta / 2 of pose + a (cos theta_k, sin theta_k).
  const Point2 o = map_->grid.origin();
  const double a = robot_.footprint.center_offset();
  const double h = std::clamp(tol.heading, 0.0, kPi), yaw = mod2pi(pose.yaw);
  int k_lo = static_cast<int>(std::floor((yaw - h) / dtheta_ + 0.5));
  int k_hi = static_cast<int>(std::floor((yaw + h) / dtheta_ + 0.5));
  if (k_hi - k_lo + 1 > p_.heading_bins) k_hi = k_lo + p_.heading_bins - 1;
  const double half = std::max(tol.position, 0.0) + 0.5 * std::abs(a) * dtheta_ + 1e-9;
  std::vector<EndBox> out;
  for (int k = k_lo; k <= k_hi; ++k) {
    const int kk = ((k % p_.heading_bins) + p_.heading_bins) % p_.heading_bins;
    const double th = kk * dtheta_, cs = std::cos(th), sn = std::sin(th);
    const double cx = pose.x + a * cs - o.x, cy = pose.y + a * sn - o.y;
    out.push_back({kk, cs * cx + sn * cy, -sn * cx + cs * cy, half});
  }
  return out;
}

std::vector<CertificateCell> ReachabilityCertifier::end_cells(const Pose2D& pose,
                                                              const EndTolerance& tol) const {
  const CertificateCell own = cell_of(pose);
  if (exact_end(tol)) return {own};
  const double hu = p_.cell, hv = p_.cell_across;
  std::vector<CertificateCell> out{own};
  for (const EndBox& b : end_boxes(pose, tol)) {
    // Cells whose rectangle meets the disk of radius b.half around (b.cu, b.cv).
    const int i0 = static_cast<int>(std::floor((b.cu - b.half) / hu));
    const int i1 = static_cast<int>(std::floor((b.cu + b.half) / hu));
    const int j0 = static_cast<int>(std::floor((b.cv - b.half) / hv));
    const int j1 = static_cast<int>(std::floor((b.cv + b.half) / hv));
    for (int j = j0; j <= j1; ++j) {
      const double dv = std::max({0.0, j * hv - b.cv, b.cv - (j + 1) * hv});
      for (int i = i0; i <= i1; ++i) {
        const double du = std::max({0.0, i * hu - b.cu, b.cu - (i + 1) * hu});
        const CertificateCell c{i, j, b.k};
        if (du * du + dv * dv <= b.half * b.half && !(c == own)) out.push_back(c);
      }
    }
  }
  return out;
}

std::vector<CertificateCell> ReachabilityCertifier::end_fan(const Pose2D& pose,
                                                            const EndTolerance& tol,
                                                            int dir) const {
  if (exact_end(tol)) return one_step_cells(cell_of(pose), dir);
  // The fan of the tolerance region: each heading cell's disk, as a square source box.
  std::vector<CertificateCell> cand = end_cells(pose, tol);
  const std::vector<OffsetBox> boxes = make_boxes(dir, 0.0, p_.step, false);
  for (const EndBox& b : end_boxes(pose, tol))
    expand_box(b.k, b.cu, b.cv, b.half, b.half, boxes, &cand);
  return distinct_free(cand, nullptr);
}

ReachabilityCertifier::CellTable ReachabilityCertifier::table_of(
    const std::vector<CertificateCell>& cells) const {
  CellTable t;
  for (const CertificateCell& c : cells) t.put(key(c), kVisited);
  return t;
}

bool ReachabilityCertifier::grow(Flood* f, const CertificateCell& c, int dir, const CellTable& stop,
                                 std::vector<CertificateCell>* fresh) const {
  f->scratch.clear();
  step_neighbours(c, dir, &f->scratch);
  for (const CertificateCell& n : f->scratch) {
    const std::uint64_t k = key(n);
    if (stop.get(k) == kVisited) return true;
    const std::uint8_t st = f->table.get(k);
    if (st == kVisited || st == kBlocked) continue;
    if (!possibly_free(n)) {
      f->table.put(k, kBlocked);
      continue;
    }
    f->table.put(k, kVisited);
    fresh->push_back(n);
  }
  return false;
}

CertificateResult ReachabilityCertifier::certify(const Pose2D& start, const Pose2D& goal,
                                                 const EndTolerance& tol) {
  CertificateResult res;
  if (!is_finite(start) || !is_finite(goal) || step_fwd_.empty() || !std::isfinite(tol.position) ||
      !std::isfinite(tol.heading) || tol.position < 0.0 || tol.heading < 0.0) {
    res.verdict = CertificateVerdict::kInvalid;
    res.reason = "non-finite pose or tolerance, or kappa_max * step outside (0, pi/2]";
    return res;
  }
  const auto deadline = deadline_from_now();
  // The cells a path's first sample (its start pose) and, sampled back from the goal, its
  // first sample (the goal pose) can lie in.
  std::vector<CertificateCell> seeds[2];   // 0: the goal's side, 1: the start's
  for (int side = 1; side >= 0; --side) {  // the start first
    for (const CertificateCell& c : end_cells(side == 0 ? goal : start, tol))
      if (possibly_free(c)) seeds[side].push_back(c);
    if (seeds[side].empty()) {
      const char* which = side == 0 ? "goal" : "start";
      res.verdict = CertificateVerdict::kUnreachable;
      res.reason = exact_end(tol) ? std::string("the ") + which + " pose is in collision"
                                  : std::string("every ") + which +
                                        " pose within the tolerance is in collision";
      return res;
    }
  }
  // A path of length L = m step + r, r in [0, step). Sampled every step from the start, its
  // last sample lies in a cell of `near_goal` (it reaches the goal within one step); sampled
  // every step back from the goal, its first sample lies in a cell of `near_start`. Each flood
  // grows from its own end with exact-length steps and meets the other end's set.
  const CellTable near_goal = table_of(end_fan(goal, tol, -1));
  const CellTable near_start = table_of(end_fan(start, tol, +1));
  const auto meets = [this](const std::vector<CertificateCell>& cells, const CellTable& t) {
    return std::any_of(cells.begin(), cells.end(),
                       [&](const CertificateCell& c) { return t.get(key(c)) == kVisited; });
  };
  if (meets(seeds[1], near_goal) || meets(seeds[0], near_start)) {
    res.reason = "no proof: the start is within one step of the goal";
    return res;
  }
  // Both floods advance in turns, so an enclosed side is found even when the other side's
  // flood is large. Index 0: cells of samples that reach the goal (dir -1); index 1: cells
  // reachable from the start (dir +1).
  Flood fl[2];
  const CellTable* other[2] = {&near_start, &near_goal};
  std::size_t head[2] = {0, 0};
  bool met[2] = {false, false};
  for (int side = 0; side < 2; ++side) {
    for (const CertificateCell& c : seeds[side]) {
      if (fl[side].table.get(key(c)) == kVisited) continue;
      fl[side].queue.push_back(c);
      fl[side].table.put(key(c), kVisited);
    }
  }
  bool out_of_budget = false;
  constexpr std::size_t kBatch = 64;
  for (std::size_t turn = 0; !(met[0] && met[1]); ++turn) {
    if ((turn & 3) == 0 && std::chrono::steady_clock::now() > deadline) {
      out_of_budget = true;
      break;
    }
    bool grew = false;
    for (int side = 0; side < 2; ++side) {
      Flood& f = fl[side];
      if (met[side]) continue;
      if (f.queue.size() > p_.max_cells) {
        met[side] = true;  // out of budget: no verdict from this side
        out_of_budget = true;
        continue;
      }
      const int dir = side == 0 ? -1 : +1;
      for (std::size_t n_exp = 0; n_exp < kBatch && head[side] < f.queue.size() && !met[side];
           ++n_exp) {
        // The queue may grow while its element is read: copy the cell first.
        const CertificateCell c = f.queue[head[side]++];
        met[side] = grow(&f, c, dir, *other[side], &f.queue);
      }
      if (!met[side] && head[side] == f.queue.size()) {
        // Exhausted without meeting the other end: the proof.
        res.verdict = CertificateVerdict::kUnreachable;
        res.cells = f.queue.size();
        res.reason = side == 0 ? "proof: the goal can only be reached from " +
                                     std::to_string(f.queue.size()) +
                                     " abstract cells, none holding the start"
                               : "proof: from the start only " + std::to_string(f.queue.size()) +
                                     " abstract cells can be reached, none next to the goal";
        return res;
      }
      grew = true;
    }
    if (!grew) break;
  }
  res.cells = fl[0].queue.size() + fl[1].queue.size();
  res.reason = out_of_budget
                   ? "no proof: budget exhausted (" + std::to_string(res.cells) + " cells)"
                   : "no proof: the abstraction connects start and goal";
  return res;
}

double ReachabilityCertifier::length_lower_bound(const Pose2D& start, const Pose2D& goal) {
  if (!is_finite(start) || !is_finite(goal) || step_fwd_.empty()) return -1.0;
  const CertificateCell cs = cell_of(start), cg = cell_of(goal);
  if (!possibly_free(cs) || !possibly_free(cg)) return std::numeric_limits<double>::infinity();
  const auto deadline = deadline_from_now();
  // L = m step + r: the m-th sample lies in `last`, and m is at least the first breadth-first
  // layer that meets `last`.
  const CellTable last = table_of(one_step_cells(cg, -1));
  if (last.get(key(cs)) == kVisited) return 0.0;
  Flood fl;
  fl.table.put(key(cs), kVisited);
  std::vector<CertificateCell> layer{cs}, next;
  for (int m = 1;; ++m) {
    next.clear();
    for (std::size_t i = 0; i < layer.size(); ++i) {
      if ((i & 255) == 0 && std::chrono::steady_clock::now() > deadline) return -1.0;
      if (grow(&fl, layer[i], +1, last, &next)) return m * p_.step;
    }
    if (next.empty()) return std::numeric_limits<double>::infinity();
    if (fl.table.size() > 4 * p_.max_cells) return -1.0;
    std::swap(layer, next);
  }
}

}  // namespace ffrs
