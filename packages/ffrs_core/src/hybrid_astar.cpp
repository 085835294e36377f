#include "ffrs_core/hybrid_astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>

namespace ffrs {
namespace {

// Open-addressing hash map from a 64-bit bin key to a node index. Its capacity follows the
// largest search so far, never the map's area; clear() costs O(capacity).
class BinTable {
 public:
  void clear() {
    if (keys_.empty())
      keys_.assign(1 << 14, 0), vals_.assign(1 << 14, -1);
    else
      std::fill(keys_.begin(), keys_.end(), 0);
    size_ = 0;
  }
  // Returns a reference to the value slot of `key` (inserting -1 if absent).
  std::int32_t& at(std::uint64_t key) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    const std::uint64_t k = key + 1;
    std::size_t m = keys_.size() - 1;
    std::size_t h = hash(k) & m;
    while (keys_[h] != 0 && keys_[h] != k) h = (h + 1) & m;
    if (keys_[h] == 0) {
      keys_[h] = k;
      vals_[h] = -1;
      ++size_;
    }
    return vals_[h];
  }
  std::int32_t find(std::uint64_t key) const {
    const std::uint64_t k = key + 1;
    std::size_t m = keys_.size() - 1;
    std::size_t h = hash(k) & m;
    while (keys_[h] != 0) {
      if (keys_[h] == k) return vals_[h];
      h = (h + 1) & m;
    }
    return -1;
  }
  std::size_t size() const { return size_; }
  // Gives back the memory of a table larger than `max_slots` (it starts small again).
  void trim(std::size_t max_slots) {
    if (keys_.size() <= max_slots) return;
    std::vector<std::uint64_t>().swap(keys_);
    std::vector<std::int32_t>().swap(vals_);
    size_ = 0;
  }

 private:
  static std::size_t hash(std::uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
  void grow() {
    std::vector<std::uint64_t> ok = std::move(keys_);
    std::vector<std::int32_t> ov = std::move(vals_);
    keys_.assign(ok.size() * 2, 0);
    vals_.assign(ok.size() * 2, -1);
    size_ = 0;
    for (std::size_t i = 0; i < ok.size(); ++i)
      if (ok[i]) at(ok[i] - 1) = ov[i];
  }
  std::vector<std::uint64_t> keys_;
  std::vector<std::int32_t> vals_;
  std::size_t size_ = 0;
};

struct Node {
  double x, y, yaw;
  double g;
  std::int32_t parent;
  double kappa;  // curvature of the primitive that led here
  double length;
  std::uint64_t bin;
  bool closed;
};

// Append-only node store in fixed chunks: growing never copies the nodes (a vector's doubling
// copies all of them at once, tens of milliseconds for a large search, which can land after the
// deadline). Chunks are kept between searches; references stay valid while it grows.
template <class T>
class ChunkedList {
 public:
  void clear() { size_ = 0; }
  std::size_t size() const { return size_; }
  // Empties the list and keeps at most `max_chunks` chunks of storage.
  void trim(std::size_t max_chunks) {
    size_ = 0;
    if (chunks_.size() > max_chunks) chunks_.resize(max_chunks);
  }
  T& operator[](std::size_t i) { return chunks_[i >> kShift][i & kMask]; }
  const T& operator[](std::size_t i) const { return chunks_[i >> kShift][i & kMask]; }
  void push_back(const T& v) {
    if ((size_ >> kShift) == chunks_.size()) chunks_.push_back(std::make_unique<T[]>(kChunk));
    (*this)[size_++] = v;
  }

 private:
  static constexpr std::size_t kShift = 14;
  static constexpr std::size_t kChunk = std::size_t{1} << kShift;
  static constexpr std::size_t kMask = kChunk - 1;
  std::vector<std::unique_ptr<T[]>> chunks_;
  std::size_t size_ = 0;
};

struct OpenItem {
  double f;
  double h;
  std::int32_t node;
  bool operator<(const OpenItem& o) const {
    return f > o.f || (f == o.f && h > o.h);  // min-heap on f, ties to the smaller h
  }
};

// A primitive: constant curvature over `length`, with precomputed sample offsets in the frame
// of its start pose.
struct Primitive {
  double kappa;
  double length;
  double cost;
  struct Sample {
    double dx, dy, cos_dyaw, sin_dyaw;
  };
  std::vector<Sample> samples;  // excluding the start pose, including the end pose
  double end_dx, end_dy, end_dyaw;
  double sample_sweep;  // [m] bound on any footprint point's travel between two samples
};

// Number of further poses, each `sweep` [m] of footprint travel beyond the last, that a pose
// with distance-field clearance `clearance` [m] proves free (0 when it proves nothing).
inline std::size_t poses_within(double clearance, double sweep) {
  return clearance > 0.0 ? static_cast<std::size_t>(0.999 * clearance / sweep) : 0;
}

// A primitive of the enclosure check with its trigonometry done once: the end pose in the
// start's frame when driven forward, and the heading rotation per checked pose.
struct CheckPrimitive {
  double kappa;               // [1/m]
  double length;              // [m]
  int n;                      // checked poses along it (the end included)
  double end_dx, end_dy;      // [m] forward end offset in the start frame
  double step_cos, step_sin;  // rotation of the heading per checked pose, driven forward
};

}  // namespace

struct HybridAStar::Impl {
  std::shared_ptr<const MapContext> map;
  std::shared_ptr<const CollisionChecker> checker;
  SearchParams p;
  double kappa;
  double radius;
  double check_step;
  std::shared_ptr<ObstacleHeuristic> heur;
  ObstacleHeuristic& h2d;
  std::vector<Primitive> prims;
  std::vector<CheckPrimitive> check_prims;              // finer primitives of the enclosure check
  std::shared_ptr<const CollisionChecker> enc_checker;  // enclosure check model
  std::size_t sparse_stride = 1;  // samples per check of the backward reachability search
  // [m] upper bound on the path length of any footprint point along one primitive: a state with
  // more clearance than this has every primitive free without checking them.
  double prim_sweep = 0.0;
  double check_sweep = 0.0;  // the same for the enclosure check's primitives and model
  ChunkedList<Node> nodes;
  std::vector<OpenItem> open;
  BinTable bins;
  BinTable back_bins;  // enclosure check
  std::vector<Pose2D> back_queue;
  // Backward reachability of the goal (Dijkstra over reversed primitives, search bins).
  struct ReachNode {
    double x, y, yaw, g;
    bool settled;
  };
  std::vector<ReachNode> reach_nodes;
  std::vector<std::pair<double, std::int32_t>> reach_open;  // min-heap with std::greater
  BinTable reach_bins;
  bool reach_closed = false;  // the backward search exhausted the goal's reachable bins
  int bins_x, bins_y;
  double origin_x, origin_y;
  ClearanceCost ccost;
  bool charge = true;  // the clearance cost is charged in the current search
  double cost_limit = std::numeric_limits<double>::infinity();  // [m] see search()
  Point2 zone_a{}, zone_b{};  // start and goal positions of the current search (no charge)
  double goal_cos = 1.0, goal_sin = 0.0;  // of the current search's goal heading

  Impl(std::shared_ptr<const MapContext> m, std::shared_ptr<const CollisionChecker> c,
       const SearchParams& params, double k, double cs, std::shared_ptr<ObstacleHeuristic> hh)
      : map(std::move(m)),
        checker(std::move(c)),
        p(params),
        kappa(k),
        radius(1.0 / k),
        check_step(cs),
        heur(std::move(hh)),
        h2d(*heur),
        ccost(map, checker->footprint(),
              params.clearance > 0 ? params.clearance + params.clearance_soft : 0.0,
              params.clearance_weight, params.clearance_tight, params.clearance_tight_weight) {
    p.heading_bins = std::max(8, p.heading_bins);
    p.curvature_steps = std::max(1, p.curvature_steps);
    p.xy_resolution = std::max(1e-3, p.xy_resolution);
    const GridMap& g = map->grid;
    origin_x = g.origin().x;
    origin_y = g.origin().y;
    bins_x = static_cast<int>(std::ceil(g.size_x() / p.xy_resolution)) + 1;
    bins_y = static_cast<int>(std::ceil(g.size_y() / p.xy_resolution)) + 1;
    for (int k2 = -p.curvature_steps; k2 <= p.curvature_steps; ++k2) {
      Primitive pr;
      pr.kappa = kappa * k2 / p.curvature_steps;
      pr.length = p.step;
      pr.cost = p.step * (1.0 + p.curve_penalty * std::abs(k2) / p.curvature_steps);
      const int n = std::max(1, static_cast<int>(std::ceil(p.step / check_step)));
      for (int s = 1; s <= n; ++s) {
        const Pose2D q = propagate({0, 0, 0}, pr.kappa, p.step * s / n);
        const double dyaw = pr.kappa * p.step * s / n;
        pr.samples.push_back({q.x, q.y, std::cos(dyaw), std::sin(dyaw)});
      }
      const Pose2D e = propagate({0, 0, 0}, pr.kappa, p.step);
      pr.end_dx = e.x;
      pr.end_dy = e.y;
      pr.end_dyaw = pr.kappa * p.step;
      pr.sample_sweep = p.step / n * (1.0 + std::abs(pr.kappa) * checker->corner_radius());
      prims.push_back(std::move(pr));
    }
    sparse_stride = static_cast<std::size_t>(std::max(1.0, std::floor(0.4 / check_step)));
    // A body point at distance r from the rear axle moves at most (1 + kappa r) times as fast as
    // the rear axle (rigid motion at curvature kappa).
    prim_sweep = p.step * (1.0 + kappa * checker->corner_radius()) + 1e-6;
    // The enclosure check must not call a reachable goal enclosed: it uses three times the
    // curvature levels and bins of half the size and heading; its step stays 1.5 bin diagonals
    // long so that every primitive leaves its bin.
    set_enclosure(checker, kappa, check_step);
  }

  void set_enclosure(std::shared_ptr<const CollisionChecker> c, double k, double step) {
    enc_checker = std::move(c);
    check_prims.clear();
    const int levels = 3 * p.curvature_steps;
    const double check_len = std::max(p.step / 1.5, 1.5 * 0.70710678 * p.xy_resolution);
    // Poses at most 0.35 m apart: sparser than the model's own step, so the set can only grow (a
    // verdict "enclosed" stays sound) and a thin wall still stops the footprint.
    const int n = std::max(1, static_cast<int>(std::ceil(check_len / std::max(step, 0.35))));
    check_sweep = check_len * (1.0 + k * enc_checker->corner_radius()) + 1e-6;
    for (int k2 = -levels; k2 <= levels; ++k2) {
      CheckPrimitive cp{};
      cp.kappa = k * k2 / levels;
      cp.length = check_len;
      cp.n = n;
      const Pose2D e = propagate({0, 0, 0}, cp.kappa, check_len);
      cp.end_dx = e.x;
      cp.end_dy = e.y;
      cp.step_cos = std::cos(cp.kappa * check_len / n);
      cp.step_sin = std::sin(cp.kappa * check_len / n);
      check_prims.push_back(cp);
    }
  }

  std::uint64_t check_bin_of(double x, double y, double yaw) const {
    const double r = 0.5 * p.xy_resolution;
    const int hb = 2 * p.heading_bins;
    const std::uint64_t bx = static_cast<std::uint64_t>(std::floor((x - origin_x) / r) + 1);
    const std::uint64_t by = static_cast<std::uint64_t>(std::floor((y - origin_y) / r) + 1);
    int bt = static_cast<int>(std::floor(mod2pi(yaw) / kTwoPi * hb + 0.5));
    if (bt >= hb) bt -= hb;
    return (static_cast<std::uint64_t>(bt) * (2 * bins_y + 4) + by) * (2 * bins_x + 4) + bx;
  }

  std::uint64_t bin_of(double x, double y, double yaw) const {
    const int bx = static_cast<int>(std::floor((x - origin_x) / p.xy_resolution));
    const int by = static_cast<int>(std::floor((y - origin_y) / p.xy_resolution));
    // yaw is in (-pi, pi] (normalised by the callers): no fmod here.
    int bt = static_cast<int>(
        std::floor((yaw < 0 ? yaw + kTwoPi : yaw) / kTwoPi * p.heading_bins + 0.5));
    if (bt >= p.heading_bins) bt -= p.heading_bins;
    if (bt < 0) bt += p.heading_bins;
    return (static_cast<std::uint64_t>(bt) * bins_y + static_cast<std::uint64_t>(by)) * bins_x +
           static_cast<std::uint64_t>(bx);
  }

  // Checks a primitive from pose (x0, y0) with heading (c, s) = (cos, sin) of its yaw; true
  // when every `stride`-th sample and the end pose are free (the start pose itself is not
  // checked). A stride > 1 can only accept more, which keeps a reachability set built with it a
  // superset of the exact one. Samples that the clearance of an earlier one proves free are not
  // checked (the same verdict).
  bool primitive_free(double x0, double y0, double c, double s, const Primitive& pr,
                      std::size_t stride = 1) const {
    const std::size_t n = pr.samples.size();
    std::size_t free_until = 0;  // samples below this index are proven free
    for (std::size_t k = stride - 1; k < n + stride - 1; k += stride) {
      const std::size_t i = std::min(k, n - 1);
      if (i < free_until) continue;
      const auto& smp = pr.samples[i];
      const double x = x0 + c * smp.dx - s * smp.dy;
      const double y = y0 + s * smp.dx + c * smp.dy;
      const double yc = c * smp.cos_dyaw - s * smp.sin_dyaw;
      const double ys = s * smp.cos_dyaw + c * smp.sin_dyaw;
      double clearance;
      if (!checker->pose_free_clearance(x, y, yc, ys, &clearance)) return false;
      free_until = i + 1 + poses_within(clearance, pr.sample_sweep);
    }
    return true;
  }

  // Collision check of a segment chain from `from`: coarse pass first (most failing shots fail
  // there), then the fine pass.
  bool chain_free(const Pose2D& from, const std::array<ArcSegment, 3>& segs) const {
    for (int pass = 0; pass < 2; ++pass) {
      const double ds = pass == 0 ? 4.0 * check_step : check_step;
      Pose2D q = from;
      for (const ArcSegment& sg : segs) {
        if (sg.length <= 0) continue;
        const int n = std::max(1, static_cast<int>(std::ceil(sg.length / ds)));
        if (!arc_free(*checker, q, std::cos(q.yaw), std::sin(q.yaw), sg.kappa, sg.length, n))
          return false;
        q = propagate(q, sg.kappa, sg.length);
      }
    }
    return true;
  }

  // True when the footprint is free at the n equally spaced poses after p (the end included)
  // along the arc of curvature kappa [1/m] and signed length [m] (negative: driven backwards).
  // The heading advances by a fixed rotation per step: no trigonometry per pose.
  static bool arc_free(const CollisionChecker& chk, const Pose2D& p, double c0, double s0,
                       double kappa, double length, int n) {
    const double ds = length / n;
    return arc_free(chk, p, c0, s0, kappa, length, n, std::cos(kappa * ds), std::sin(kappa * ds));
  }
  // Same with the heading rotation per pose (cos and sin of kappa * length / n) given. Poses that
  // the clearance of an earlier one proves free are not checked (the same verdict).
  static bool arc_free(const CollisionChecker& chk, const Pose2D& p, double c0, double s0,
                       double kappa, double length, int n, double cd, double sd) {
    const double ds = length / n;
    const bool straight = std::abs(kappa * length) < 1e-9;
    const double sweep = std::abs(ds) * (1.0 + std::abs(kappa) * chk.corner_radius());
    std::size_t free_until = 0;  // poses up to this index are proven free
    double c = c0, s = s0;
    for (int k = 1; k <= n; ++k) {
      double x, y;
      if (straight) {
        x = p.x + c0 * ds * k;
        y = p.y + s0 * ds * k;
      } else {
        const double nc = c * cd - s * sd;
        s = s * cd + c * sd;
        c = nc;
        x = p.x + (s - s0) / kappa;
        y = p.y - (c - c0) / kappa;
      }
      if (static_cast<std::size_t>(k) <= free_until) continue;
      double clearance;
      if (!chk.pose_free_clearance(x, y, c, s, &clearance)) return false;
      free_until = static_cast<std::size_t>(k) + poses_within(clearance, sweep);
    }
    return true;
  }

  // Shortens a found chain: from each boundary pose P[i] of its segments, the farthest
  // boundary P[j] (tried at j = m, then halving the distance back to i) joined to P[i] by a
  // collision-free Dubins path shorter than the chain between them replaces that stretch. The
  // candidates of a pair, in turn: the shortest Dubins path at `shortcut_gentle_factor` times the
  // search radius (gentle arcs keep the curvature variation low), then the Dubins paths at the
  // search radius itself, shortest first. `shortcut_passes` passes run over the chain, each on
  // the previous one's result. Exact poses are kept at both ends of every replacement, so start
  // and goal stay exact; at most `shortcut_checks` Dubins paths are collision-checked in all.
  std::vector<ArcSegment> shortcut(const Pose2D& start, std::vector<ArcSegment> segs) {
    int checks = 0;
    for (int pass = 0; pass < p.shortcut_passes && checks < p.shortcut_checks; ++pass) {
      bool changed = false;
      segs = shortcut_pass(start, segs, &checks, &changed);
      if (!changed) break;
    }
    return segs;
  }

  std::vector<ArcSegment> shortcut_pass(const Pose2D& start, const std::vector<ArcSegment>& segs,
                                        int* checks, bool* changed) {
    const std::size_t m = segs.size();
    if (m < 3) return segs;
    std::vector<Pose2D> pose(m + 1);
    // Cost (arc length plus clearance cost) up to each boundary [m].
    std::vector<double> at(m + 1, 0.0);
    pose[0] = start;
    for (std::size_t k = 0; k < m; ++k) {
      pose[k + 1] = propagate(pose[k], segs[k].kappa, segs[k].length);
      at[k + 1] =
          at[k] + segs[k].length + chain_penalty(pose[k], std::array<ArcSegment, 1>{segs[k]});
    }
    // The first free candidate between a and b cheaper than `limit` [m], or nullptr. A
    // candidate's cost includes its clearance cost, so a shortcut never trades clearance for
    // length beyond what the search's cost allows.
    std::array<DubinsPath, 6> cand{};
    auto cheaper = [&](const Pose2D& a, const DubinsPath& d, double limit) {
      return d.length() + chain_penalty(a, d.segments(), limit - d.length()) < limit;
    };
    auto join = [&](const Pose2D& a, const Pose2D& b, double limit) -> const DubinsPath* {
      if (p.shortcut_gentle_factor > 1.0) {
        cand[0] = dubins_shortest(a, b, p.shortcut_gentle_factor * radius);
        if (cand[0].valid && cand[0].length() < limit) {
          ++*checks;
          if (chain_free(a, cand[0].segments()) && cheaper(a, cand[0], limit)) return &cand[0];
        }
      }
      const int n = dubins_all(a, b, radius, &cand);
      for (int k = 0; k < n && cand[k].length() < limit && *checks < p.shortcut_checks; ++k) {
        ++*checks;
        if (chain_free(a, cand[k].segments()) && cheaper(a, cand[k], limit)) return &cand[k];
      }
      return nullptr;
    };
    std::vector<ArcSegment> out;
    out.reserve(m);
    std::size_t i = 0;
    while (i < m) {
      std::size_t next = i + 1;
      for (std::size_t j = m; j >= i + 2 && *checks < p.shortcut_checks; j = i + (j - i) / 2) {
        const DubinsPath* d = join(pose[i], pose[j], at[j] - at[i] - 0.05);
        if (!d) continue;
        for (const ArcSegment& sg : d->segments())
          if (sg.length > 1e-9) out.push_back(sg);
        next = j;
        *changed = true;
        break;
      }
      if (next == i + 1) out.push_back(segs[i]);
      i = next;
    }
    return out;
  }

  // Clearance cost per metre at a pose (0 inside the end zones or with the cost off).
  double pen(double x, double y, double c, double s) const {
    if (!charge || !ccost.enabled()) return 0.0;
    const double z2 = p.clearance_end_zone * p.clearance_end_zone;
    const double ax = x - zone_a.x, ay = y - zone_a.y, bx = x - zone_b.x, by = y - zone_b.y;
    if (ax * ax + ay * ay < z2 || bx * bx + by * by < z2) return 0.0;
    return ccost.penalty(x, y, c, s);
  }

  // Clearance cost of a segment chain from `from` (sub-steps of at most 0.8 m, as on the
  // primitives, each charged at its midpoint) [m of extra length]; stops early once it exceeds
  // `bound` (the caller only needs to know that it does).
  template <class Segs>
  double chain_penalty(const Pose2D& from, const Segs& segs,
                       double bound = std::numeric_limits<double>::infinity()) const {
    if (!charge || !ccost.enabled()) return 0.0;
    double total = 0.0;
    Pose2D q = from;
    for (const ArcSegment& sg : segs) {
      if (sg.length <= 0) continue;
      const int n = std::max(1, static_cast<int>(std::ceil(sg.length / 0.8)));
      const double ds = sg.length / n;
      // The heading advances by a fixed rotation per sub-step.
      const double cd = std::cos(sg.kappa * ds), sd = std::sin(sg.kappa * ds);
      const Pose2D m0 = propagate(q, sg.kappa, 0.5 * ds);
      double c = std::cos(m0.yaw), s = std::sin(m0.yaw), x = m0.x, y = m0.y;
      for (int k = 0; k < n; ++k) {
        if (k > 0) {
          if (std::abs(sg.kappa) < 1e-9) {
            x += c * ds;
            y += s * ds;
          } else {
            const double nc = c * cd - s * sd, ns = s * cd + c * sd;
            x += (ns - s) / sg.kappa;
            y -= (nc - c) / sg.kappa;
            c = nc;
            s = ns;
          }
        }
        total += ds * pen(x, y, c, s);
        if (total > bound) return total;
      }
      q = propagate(q, sg.kappa, sg.length);
    }
    return total;
  }

  // Heading (c, s) = (cos, sin) of yaw; goal_cos, goal_sin: the goal's.
  double heuristic(double x, double y, double yaw, double c, double s, const Pose2D& goal) {
    // Once the goal's backward-reachable set is known to be closed, states outside it are
    // dead ends (+inf).
    if (!in_reach(x, y, yaw)) return std::numeric_limits<double>::infinity();
    const double hd = dubins_distance({x, y, yaw}, c, s, goal, goal_cos, goal_sin, radius);
    const double hg = h2d.cost(x, y);
    return std::max(hd, hg);
  }

  // False only when the backward-reachable set is closed and the state's bin is not in it.
  bool in_reach(double x, double y, double yaw) const {
    if (!reach_closed) return true;
    const std::int32_t i = reach_bins.find(bin_of(x, y, yaw));
    return i >= 0 && reach_nodes[i].settled;
  }

  // Backward reachability of the goal over the search's own bins and footprint (Dijkstra order,
  // so that a budget-limited run covers the cheapest neighbourhood): a predecessor r of a
  // settled state q is the pose from which primitive pr ends at q; r counts when r and the
  // primitive are free (sparse check: a superset). Settles at most `backward_budget` bins; when
  // the set is exhausted first, reach_closed is set and every bin outside it is a dead end.
  void build_backward_reach(const Pose2D& goal, std::chrono::steady_clock::time_point deadline,
                            std::size_t* settled) {
    reach_nodes.clear();
    reach_open.clear();
    reach_bins.clear();
    const std::greater<std::pair<double, std::int32_t>> cmp;
    const GridMap& grid = map->grid;
    // A bin is worth (re)opening when it is new, or open with a higher cost.
    auto improves = [&](std::uint64_t b, double g) {
      const std::int32_t e = reach_bins.find(b);
      return e < 0 || (!reach_nodes[e].settled && reach_nodes[e].g > g);
    };
    auto open_bin = [&](std::uint64_t b, double x, double y, double yaw, double g) {
      std::int32_t& slot = reach_bins.at(b);
      if (slot < 0) {
        slot = static_cast<std::int32_t>(reach_nodes.size());
        reach_nodes.push_back({x, y, yaw, g, false});
      } else {
        reach_nodes[slot] = {x, y, yaw, g, false};
      }
      reach_open.push_back({g, slot});
      std::push_heap(reach_open.begin(), reach_open.end(), cmp);
    };
    auto seed = [&](const Pose2D& q, double g) {
      const std::uint64_t b = bin_of(q.x, q.y, q.yaw);
      if (improves(b, g)) open_bin(b, q.x, q.y, q.yaw, g);
    };
    seed(goal, 0.0);
    // The forward search ends with a Dubins shot, whose last piece may be shorter than a
    // primitive: poses a fraction of a step back along each primitive's arc reach the goal too.
    for (const Primitive& pr : prims) {
      const int n = static_cast<int>(pr.samples.size());
      for (int k = 1; k < n; ++k) {
        const double d = pr.length * k / n;
        const Pose2D q = propagate(goal, pr.kappa, -d);
        if (!grid.contains(q.x, q.y) || !checker->pose_free(q)) break;
        seed({q.x, q.y, normalize_angle(q.yaw)}, pr.cost * d / pr.length);
      }
    }
    std::size_t n_settled = 0;
    bool exhausted = true;
    while (!reach_open.empty()) {
      std::pop_heap(reach_open.begin(), reach_open.end(), cmp);
      const auto [gq, qi] = reach_open.back();
      reach_open.pop_back();
      if (reach_nodes[qi].settled || gq > reach_nodes[qi].g) continue;
      if (n_settled >= static_cast<std::size_t>(p.backward_budget) ||
          ((n_settled & 255) == 255 && std::chrono::steady_clock::now() > deadline)) {
        exhausted = false;
        break;
      }
      reach_nodes[qi].settled = true;
      ++n_settled;
      const ReachNode q = reach_nodes[qi];
      // Far from obstacles every predecessor and its primitive to q are free (every footprint
      // point of them lies within prim_sweep of q's footprint): the same verdict unchecked.
      const bool all_free =
          checker->clearance_bound(q.x, q.y, std::cos(q.yaw), std::sin(q.yaw)) > prim_sweep;
      for (const Primitive& pr : prims) {
        double ryaw = q.yaw - pr.end_dyaw;
        if (ryaw > kPi) ryaw -= kTwoPi;
        if (ryaw <= -kPi) ryaw += kTwoPi;
        const double c = std::cos(ryaw), sn = std::sin(ryaw);
        const double rx = q.x - (c * pr.end_dx - sn * pr.end_dy);
        const double ry = q.y - (sn * pr.end_dx + c * pr.end_dy);
        if (!grid.contains(rx, ry)) continue;
        const std::uint64_t b = bin_of(rx, ry, ryaw);
        const double g = q.g + pr.cost;
        if (!improves(b, g)) continue;
        if (!all_free && (!checker->pose_free_cs(rx, ry, c, sn) ||
                          !primitive_free(rx, ry, c, sn, pr, sparse_stride)))
          continue;
        open_bin(b, rx, ry, ryaw, g);
      }
    }
    reach_closed = exhausted;
    *settled = n_settled;
  }

  // Backward reachability from the goal with reversed primitives. Returns true when the set of
  // bins from which the goal can be reached is exhausted within the budget without containing
  // the start bin, i.e. the goal is enclosed.
  // Reachability from `from` with the enclosure model: backwards (states that reach `from`
  // driving forward) or forwards. True when that set is exhausted within the budget without
  // meeting `other`'s bin, i.e. `from` is enclosed.
  bool enclosed(const Pose2D& from, const Pose2D& other, bool backwards, std::size_t budget,
                std::chrono::steady_clock::time_point deadline, const CancelFn& cancel,
                std::size_t* visited) {
    const double dir = backwards ? -1.0 : 1.0;
    const Pose2D goal = from, start = other;
    back_bins.clear();
    back_queue.clear();
    back_queue.push_back(goal);
    back_bins.at(check_bin_of(goal.x, goal.y, goal.yaw)) = 0;
    const std::uint64_t start_bin = check_bin_of(start.x, start.y, start.yaw);
    std::size_t head = 0;
    while (head < back_queue.size()) {
      if (back_bins.size() > budget) {
        *visited = back_bins.size();
        return false;
      }
      // Out of time or cancelled: no verdict (the search loop reports why).
      if ((head & 255) == 255 &&
          (std::chrono::steady_clock::now() > deadline || (cancel && cancel()))) {
        *visited = back_bins.size();
        return false;
      }
      const Pose2D q = back_queue[head++];
      const double qc = std::cos(q.yaw), qs = std::sin(q.yaw);
      // Far from obstacles every check primitive from q is free: the same verdict unchecked.
      const bool all_free = enc_checker->clearance_bound(q.x, q.y, qc, qs) > check_sweep;
      for (const CheckPrimitive& pr : check_prims) {
        // Driving the primitive backwards: a predecessor state that reaches q going forward.
        // Backwards the end offset mirrors along the heading and the rotation reverses.
        const double ex = dir * pr.end_dx, ey = pr.end_dy;
        const Pose2D r{q.x + qc * ex - qs * ey, q.y + qs * ex + qc * ey,
                       normalize_angle(q.yaw + dir * pr.kappa * pr.length)};
        // Outside the map a pose is never free; its bin index would not be representable.
        if (!enc_checker->map().grid.contains(r.x, r.y)) continue;
        const std::uint64_t b = check_bin_of(r.x, r.y, r.yaw);
        if (back_bins.find(b) >= 0) continue;
        if (!all_free && !arc_free(*enc_checker, q, qc, qs, pr.kappa, dir * pr.length, pr.n,
                                   pr.step_cos, dir * pr.step_sin))
          continue;
        if (b == start_bin) {
          *visited = back_bins.size();
          return false;
        }
        back_bins.at(b) = 0;
        back_queue.push_back(r);
      }
    }
    *visited = back_bins.size();
    return true;
  }

  // After a search: storage kept for the next one is bounded (about 10 MB for 131,072 states);
  // a larger search's memory is given back, so a long-running planner with several workers
  // holds only what ordinary searches need.
  void trim() {
    constexpr std::size_t kKeepChunks = 8, kKeepSlots = std::size_t{1} << 18;
    nodes.trim(kKeepChunks);
    bins.trim(kKeepSlots);
    back_bins.trim(kKeepSlots);
    reach_bins.trim(kKeepSlots);
    if (open.capacity() > kKeepSlots) std::vector<OpenItem>().swap(open);
  }

  SearchResult run(Pose2D start, Pose2D goal, std::chrono::steady_clock::time_point deadline,
                   const CancelFn& cancel) {
    struct TrimAfter {
      Impl* self;
      ~TrimAfter() { self->trim(); }
    } trim_after{this};
    start.yaw = normalize_angle(start.yaw);
    goal.yaw = normalize_angle(goal.yaw);
    SearchResult res;
    nodes.clear();
    open.clear();
    bins.clear();
    reach_closed = false;
    zone_a = {start.x, start.y};
    zone_b = {goal.x, goal.y};
    h2d.reset({goal.x, goal.y}, {start.x, start.y});
    if (!h2d.connected(start.x, start.y, goal.x, goal.y)) {
      res.status = SearchStatus::kNoPath;
      res.reason =
          "start and goal lie in different free areas of the map (no corridor wide "
          "enough for the robot connects them)";
      return res;
    }

    goal_cos = std::cos(goal.yaw);
    goal_sin = std::sin(goal.yaw);
    const double h0 =
        heuristic(start.x, start.y, start.yaw, std::cos(start.yaw), std::sin(start.yaw), goal);
    if (!std::isfinite(h0)) {
      res.status = SearchStatus::kNoPath;
      res.reason = "goal is not connected to the start on the grid (no corridor wide enough)";
      res.heuristic_cells = h2d.settled();
      return res;
    }
    const std::uint64_t start_bin = bin_of(start.x, start.y, start.yaw);
    nodes.push_back({start.x, start.y, start.yaw, 0.0, -1, 0.0, 0.0, start_bin, false});
    bins.at(start_bin) = 0;
    open.push_back({p.heuristic_weight * h0, h0, 0});
    bool enclosure_checked = p.enclosure_check_after <= 0;
    double weight = p.heuristic_weight;
    int since_shot = 0;
    // The cheapest collision-free analytic shot so far (its clearance cost included): the search
    // ends with it once no open state promises a cheaper path, or when it runs out of states or
    // budget.
    struct Shot {
      double cost = std::numeric_limits<double>::infinity();  // total path cost [m]
      std::int32_t node = -1;
      DubinsPath path;
    } best;
    std::size_t best_by = 0;  // expansion count at which the first shot in hand is kept
    auto finish = [&](const Shot& sh) {
      std::vector<ArcSegment> segs;
      for (std::int32_t n = sh.node; nodes[n].parent >= 0; n = nodes[n].parent)
        segs.push_back({nodes[n].kappa, nodes[n].length});
      std::reverse(segs.begin(), segs.end());
      for (const ArcSegment& sg : sh.path.segments())
        if (sg.length > 1e-9) segs.push_back(sg);
      res.segments = p.shortcut ? shortcut(start, std::move(segs)) : std::move(segs);
      res.length = total_length(res.segments);
      res.status = SearchStatus::kOk;
      res.reason.clear();
      res.heuristic_cells = h2d.settled();
      return res;
    };

    while (!open.empty()) {
      std::pop_heap(open.begin(), open.end());
      const OpenItem item = open.back();
      open.pop_back();
      // The shot in hand is kept once no open state's lower bound (g + h, unweighted: a
      // weighted bound would let a shot keep up to (weight - 1) h of avoidable clearance cost)
      // promises less, or once the search has spent as many expansions again (at least
      // shot_patience) looking for a cheaper one: where the clearance cost cannot be avoided,
      // the heuristic does not know it, and proving the shot the cheapest would flood the map.
      if (best.node >= 0 && (best.cost <= nodes[item.node].g + item.h || res.expansions >= best_by))
        return finish(best);
      Node& cur = nodes[item.node];
      if (cur.closed || bins.find(cur.bin) != item.node) continue;
      cur.closed = true;
      ++res.expansions;

      if ((res.expansions & 255) == 0) {
        if (std::chrono::steady_clock::now() > deadline) {
          res.status = SearchStatus::kTimeout;
          res.reason = "search time budget exhausted after " + std::to_string(res.expansions) +
                       " expansions";
          break;
        }
        if (cancel && cancel()) {
          res.status = SearchStatus::kCancelled;
          res.reason = "cancelled after " + std::to_string(res.expansions) + " expansions";
          break;
        }
      }
      if (res.expansions > static_cast<std::size_t>(p.max_expansions)) {
        res.status = SearchStatus::kExpansionLimit;
        res.reason = "expansion budget of " + std::to_string(p.max_expansions) + " exhausted";
        break;
      }
      const bool first_check =
          !enclosure_checked && res.expansions > static_cast<std::size_t>(p.enclosure_check_after);
      const bool recheck =
          p.enclosure_recheck_after > 0 &&
          res.expansions == static_cast<std::size_t>(p.enclosure_recheck_after) + 1;
      if (first_check || recheck) {
        enclosure_checked = true;
        std::size_t visited = 0;
        const std::size_t budget =
            static_cast<std::size_t>(first_check ? p.enclosure_budget : p.enclosure_recheck_budget);
        if (enclosed(goal, start, true, budget, deadline, cancel, &visited)) {
          res.status = SearchStatus::kNoPath;
          res.reason = "the goal pose can only be reached from an enclosed area (" +
                       std::to_string(visited) + " states) that does not contain the start";
          res.enclosure_proof = true;
          break;
        }
        if (enclosed(start, goal, false, budget, deadline, cancel, &visited)) {
          res.status = SearchStatus::kNoPath;
          res.reason = "from the start pose only an enclosed area (" + std::to_string(visited) +
                       " states) can be reached, without the goal";
          res.enclosure_proof = true;
          break;
        }
      }

      if (p.backward_after > 0 && res.expansions == static_cast<std::size_t>(p.backward_after)) {
        build_backward_reach(goal, deadline, &res.backward_bins);
        if (reach_closed) {
          // States that cannot reach the goal leave the open list (the others keep their f).
          std::size_t kept = 0;
          for (const OpenItem& o : open) {
            const Node& n = nodes[o.node];
            if (!n.closed && bins.find(n.bin) == o.node && in_reach(n.x, n.y, n.yaw))
              open[kept++] = o;
          }
          open.resize(kept);
          std::make_heap(open.begin(), open.end());
          if (!in_reach(cur.x, cur.y, cur.yaw)) {
            if (open.empty()) {
              res.status = SearchStatus::kNoPath;
              res.reason = "at the search margin the goal pose can only be reached from about " +
                           std::to_string(res.backward_bins) +
                           " states (binned backward search), none of which the search reached";
              break;
            }
            continue;  // this state cannot reach the goal either
          }
        }
      }

      if (p.escalate_every > 0 && res.expansions % p.escalate_every == 0 &&
          weight < p.max_heuristic_weight) {
        weight = std::min(p.max_heuristic_weight, weight * p.escalate_factor);
        for (OpenItem& o : open) o.f = nodes[o.node].g + weight * o.h;
        std::make_heap(open.begin(), open.end());
      }

      // Analytic expansion, more often near the goal.
      const int interval = std::max(1, static_cast<int>(std::ceil(item.h / p.analytic_every)));
      if (++since_shot >= interval) {
        since_shot = 0;
        std::array<DubinsPath, 6> shots{};
        const Pose2D from{cur.x, cur.y, cur.yaw};
        const int ns = dubins_all(from, goal, radius, &shots);
        for (int k = 0; k < std::min(ns, 3); ++k) {
          if (shots[k].length() > 1.5 * shots[0].length() + 2.0) break;
          if (cur.g + shots[k].length() >= best.cost) continue;
          if (cur.g + shots[k].length() > cost_limit) continue;
          ++res.dubins_shots;
          if (!chain_free(from, shots[k].segments())) continue;
          const double base_cost = cur.g + shots[k].length();
          const double cost =
              base_cost + chain_penalty(from, shots[k].segments(), best.cost - base_cost);
          if (cost < best.cost && cost <= cost_limit) {
            if (best.node < 0)
              best_by = res.expansions +
                        std::max(res.expansions, static_cast<std::size_t>(p.shot_patience));
            best.cost = cost;
            best.node = item.node;
            best.path = shots[k];
          }
        }
        // Nothing open can be cheaper than a shot that costs no more than this state promised.
        if (best.node >= 0 && best.cost <= cur.g + item.h) return finish(best);
      }

      const Node base = cur;  // copy: the loop below appends to nodes
      const double c = std::cos(base.yaw), s = std::sin(base.yaw);
      // Far from obstacles every primitive is free (same verdict as checking its samples).
      const bool all_free = checker->clearance_bound(base.x, base.y, c, s) > prim_sweep;
      for (const Primitive& pr : prims) {
        const double nx = base.x + c * pr.end_dx - s * pr.end_dy;
        const double ny = base.y + s * pr.end_dx + c * pr.end_dy;
        double nyaw = base.yaw + pr.end_dyaw;  // |end_dyaw| < pi: one wrap suffices
        if (nyaw > kPi) nyaw -= kTwoPi;
        if (nyaw <= -kPi) nyaw += kTwoPi;
        const std::uint64_t b = bin_of(nx, ny, nyaw);
        const std::int32_t existing = bins.find(b);
        double g = base.g + pr.cost;
        if (base.parent >= 0) g += p.switch_penalty * std::abs(pr.kappa - base.kappa) / kappa;
        if (existing >= 0) {
          const Node& e = nodes[existing];
          if (e.closed || e.g <= g) continue;
        }
        // The end heading turned from the base's (the last sample is the end pose).
        const auto& end = pr.samples.back();
        const double ec = c * end.cos_dyaw - s * end.sin_dyaw;
        const double es = s * end.cos_dyaw + c * end.sin_dyaw;
        if (!all_free && !primitive_free(base.x, base.y, c, s, pr)) continue;
        if (charge && ccost.enabled()) {
          // Clearance cost at the primitive's middle and end poses.
          const auto& mid = pr.samples[(pr.samples.size() - 1) / 2];
          const double mx = base.x + c * mid.dx - s * mid.dy;
          const double my = base.y + s * mid.dx + c * mid.dy;
          const double mc = c * mid.cos_dyaw - s * mid.sin_dyaw;
          const double ms = s * mid.cos_dyaw + c * mid.sin_dyaw;
          g += 0.5 * pr.length * (pen(mx, my, mc, ms) + pen(nx, ny, ec, es));
          if (existing >= 0 && nodes[existing].g <= g) continue;
        }
        const double h = heuristic(nx, ny, nyaw, ec, es, goal);
        if (!std::isfinite(h)) continue;
        if (g + h > cost_limit) continue;
        const std::int32_t idx = static_cast<std::int32_t>(nodes.size());
        nodes.push_back({nx, ny, nyaw, g, item.node, pr.kappa, pr.length, b, false});
        bins.at(b) = idx;
        open.push_back({g + weight * h, h, idx});
        std::push_heap(open.begin(), open.end());
      }
    }
    // Out of states or budget with a collision-free shot in hand: that path (its cost is only
    // not proven the lowest). A cancelled search returns nothing.
    if (best.node >= 0 && res.status != SearchStatus::kCancelled) return finish(best);
    if (res.status == SearchStatus::kNoPath && res.reason.empty() && reach_closed)
      res.reason = "at the search margin the goal pose can only be reached from about " +
                   std::to_string(res.backward_bins) +
                   " states (binned backward search); the search explored all of them it could "
                   "reach (" +
                   std::to_string(res.expansions) + " expansions) without a connection";
    if (res.status == SearchStatus::kNoPath && res.reason.empty())
      res.reason = "every reachable state was explored (" + std::to_string(res.expansions) +
                   " expansions) without a collision-free connection to the goal";
    res.heuristic_cells = h2d.settled();
    return res;
  }
};

HybridAStar::HybridAStar(std::shared_ptr<const MapContext> map,
                         std::shared_ptr<const CollisionChecker> checker,
                         const SearchParams& params, double kappa, double check_step,
                         std::shared_ptr<ObstacleHeuristic> heuristic)
    : impl_(std::make_unique<Impl>(std::move(map), std::move(checker), params, kappa, check_step,
                                   std::move(heuristic))) {}

HybridAStar::~HybridAStar() = default;

void HybridAStar::set_enclosure_model(std::shared_ptr<const CollisionChecker> checker, double kappa,
                                      double check_step) {
  impl_->set_enclosure(std::move(checker), kappa, check_step);
}

SearchResult HybridAStar::search(const Pose2D& start, const Pose2D& goal,
                                 std::chrono::steady_clock::time_point deadline,
                                 const CancelFn& cancel, bool clearance_cost, double cost_limit) {
  struct Restore {
    Impl* impl;
    ~Restore() {
      impl->charge = true;
      impl->heur->set_clearance_charged(true);
      impl->cost_limit = std::numeric_limits<double>::infinity();
    }
  } restore{impl_.get()};
  impl_->cost_limit = cost_limit;
  impl_->charge = clearance_cost;
  impl_->heur->set_clearance_charged(clearance_cost);
  return impl_->run(start, goal, deadline, cancel);
}

double HybridAStar::chain_cost(const Pose2D& from, const std::vector<ArcSegment>& segments,
                               Point2 zone_a, Point2 zone_b) {
  impl_->zone_a = zone_a;
  impl_->zone_b = zone_b;
  return total_length(segments) + impl_->chain_penalty(from, segments);
}

double total_length(const std::vector<ArcSegment>& segments) {
  double l = 0.0;
  for (const auto& s : segments) l += s.length;
  return l;
}

Path sample_segments(const Pose2D& start, const std::vector<ArcSegment>& segments, int n) {
  Path out;
  if (segments.empty()) return {start};
  const double total = total_length(segments);
  n = std::max(1, n);
  out.reserve(n + 1);
  out.push_back(start);
  Pose2D seg_start = start;
  std::size_t si = 0;
  double seg_pos = 0.0;  // arc length at the start of segment si
  for (int k = 1; k < n; ++k) {
    const double s = total * k / n;
    while (si + 1 < segments.size() && s > seg_pos + segments[si].length) {
      seg_start = propagate(seg_start, segments[si].kappa, segments[si].length);
      seg_pos += segments[si].length;
      ++si;
    }
    out.push_back(propagate(seg_start, segments[si].kappa, s - seg_pos));
  }
  // The end pose exactly, integrated over all segments.
  Pose2D e = start;
  for (const auto& sg : segments) e = propagate(e, sg.kappa, sg.length);
  out.push_back(e);
  return out;
}

}  // namespace ffrs
