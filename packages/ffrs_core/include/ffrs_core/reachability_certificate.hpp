/**
 * @file reachability_certificate.hpp
 * @brief Sound proofs that no forward, curvature-bounded, collision-free path joins two poses,
 *        and sound lower bounds on the length of such a path.
 *
 * The planner's own enclosure checks (hybrid_astar.cpp) follow one representative pose per bin
 * and a few primitives, so their "enclosed" verdicts are strong evidence, not proofs. This module
 * gives proofs, for the continuous problem the planner solves: a path x(s), s in [0, L], of the
 * rear-axle point with heading theta(s), |theta'(s)| <= kappa_max, forward only, whose footprint
 * (RobotModel, closed rectangle) never overlaps a blocked cell or leaves the map, from the exact
 * start pose to the exact goal pose.
 *
 * Method: an over-approximating abstraction on cells of (x, y, theta) of the footprint centre.
 * Sample any such path every `step` of arc length, from the start (the last piece, shorter than
 * a step, ends at the goal) or back from the goal (the first piece is the short one). Then
 *  - every sample is collision-free, so the footprint eroded by the cell's worst displacement
 *    (half the cell, plus dtheta / 2 times the footprint's circumradius) is free at the centre of
 * the sample's cell: cells that fail this test hold no collision-free pose at all (cells are
 *    aligned with their heading, so they can be long along it and thin across it);
 *  - two consecutive samples lie in cells joined by an edge: the edge set contains every cell
 *    that can hold the end of a path of length `step` started anywhere in the cell. For an end
 *    heading psi in a heading cell, every heading profile lies between the envelopes
 *    max(-k s, psi_lo - k (L - s)) and min(k s, psi_hi + k (L - s)), which bound the end's
 *    offset across (closed form) and along (outward Riemann sum) the start heading; the cells'
 *    own size and heading spread are added as boxes. The short piece at the far end is covered
 *    by a one-step fan of cells around that end (offsets of any length up to `step`).
 * So the cells of the samples form a walk in this graph between the two ends. When a flood of
 * the graph from one end (both run in turns) is exhausted without meeting the other end's fan, no
 * such path exists (Dolgov et al.'s hybrid-state lattice gives no such guarantee: it is complete
 * only up to its resolution). The abstraction is coarser than the robot (cells let it slip
 * sideways by about a cell per step), so a failed proof says nothing.
 *
 * With an EndTolerance the proof covers every path that starts at any pose near the start and
 * ends at any pose near the goal: the floods start from every cell that can hold such a pose,
 * and the one-step fans are taken of those cells grown by the tolerance. This makes a proof
 * robust against checkers that accept ends within a tolerance (the bench README accepts 0.5 m).
 */
#pragma once
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ffrs_core/collision_checker.hpp"
#include "ffrs_core/robot.hpp"
#include "ffrs_core/types.hpp"

namespace ffrs {

/// @brief Resolution and budget of the abstraction.
struct CertificateParams {
  double cell = 0.05;                 ///< [m] position cell along the cell's heading
  double cell_across = 0.0;           ///< [m] position cell across it (0: same as `cell`)
  int heading_bins = 360;             ///< heading cells over 2 pi
  double step = 2.0;                  ///< [m] sample spacing, kappa_max * step <= pi / 2
  std::size_t max_cells = 4'000'000;  ///< flood budget per direction (cells visited)
  double time_budget_s = 30.0;        ///< [s] wall-time budget of one certify() call
};

/// @brief Slack at both ends of a query: a path may start at any pose whose position lies within
/// `position` [m] of the start and whose heading lies within `heading` [rad] of the start's (and
/// likewise end near the goal). Zero: the exact poses.
struct EndTolerance {
  double position = 0.0;  ///< [m], >= 0
  double heading = 0.0;   ///< [rad], in [0, pi]
};

/// @brief Outcome of certify().
enum class CertificateVerdict {
  kUnreachable,  ///< proof: no path exists (see `reason` for the side that is enclosed)
  kNotProven,    ///< the abstraction connects the poses, or a budget ran out
  kInvalid,      ///< bad input (non-finite pose, bad parameters, pose off the map)
};

/// @brief Result of certify().
struct CertificateResult {
  CertificateVerdict verdict = CertificateVerdict::kNotProven;
  std::size_t cells = 0;  ///< cells in the exhausted flood (proof) or visited in total
  std::string reason;     ///< human-readable: which side is enclosed, or why no proof
};

/// @brief One cell of the abstraction: heading cell k (centred on theta_k = k * 2 pi /
/// heading_bins) and position cell (iu, iv) of the footprint centre in the frame of theta_k
/// (iu along it, iv across it, from the map origin).
struct CertificateCell {
  int iu = 0;
  int iv = 0;
  int k = 0;
  bool operator==(const CertificateCell& o) const { return iu == o.iu && iv == o.iv && k == o.k; }
};

/// @brief The abstraction of one map and robot; not thread-safe (one per thread).
class ReachabilityCertifier {
 public:
  ReachabilityCertifier(std::shared_ptr<const MapContext> map, const RobotModel& robot,
                        const CertificateParams& params);

  /// @brief Tries to prove that no path joins start and goal (both rear-axle poses [m, rad]),
  /// or with `tol`, no path from any pose within `tol` of the start to any within `tol` of the
  /// goal.
  CertificateResult certify(const Pose2D& start, const Pose2D& goal, const EndTolerance& tol = {});

  /// @brief Lower bound [m] on the length of every path from start to goal, by breadth-first
  /// layers of edges of exactly `step` (the last, shorter piece counts 0). Negative when the
  /// budget runs out first; +infinity when no path exists.
  double length_lower_bound(const Pose2D& start, const Pose2D& goal);

  /// @brief Cell holding a rear-axle pose (its footprint centre and heading).
  CertificateCell cell_of(const Pose2D& pose) const;
  /// @brief False only when no pose in the cell is collision-free (eroded-footprint test).
  bool possibly_free(const CertificateCell& c) const;
  /// @brief Every cell that can hold a pose reached from (dir = +1) or reaching (dir = -1) a
  /// pose of `c` along a forward path of length in [min_len, max_len] [m], max_len <= step;
  /// cells outside the map are left out. Appends to `out`.
  void neighbours(const CertificateCell& c, int dir, double min_len, double max_len,
                  std::vector<CertificateCell>* out) const;
  /// @brief Every cell that can hold a pose reached from (dir = +1) or reaching (dir = -1) a
  /// pose of `c` along a forward path of length exactly `step` (tighter: the end's lateral
  /// offset is bounded for each end heading). Appends to `out`.
  void step_neighbours(const CertificateCell& c, int dir, std::vector<CertificateCell>* out) const;
  /// @brief Every cell that can hold a pose within `tol` of `pose` ({cell_of(pose)} for a zero
  /// tolerance); not filtered by possibly_free().
  std::vector<CertificateCell> end_cells(const Pose2D& pose, const EndTolerance& tol) const;
  /// @brief The possibly-free cells that can hold a pose reached from (dir = +1) or reaching
  /// (dir = -1) a pose within `tol` of `pose` along a forward path of length in [0, step].
  std::vector<CertificateCell> end_fan(const Pose2D& pose, const EndTolerance& tol, int dir) const;
  /// @brief Erosion of the footprint's sides used by possibly_free() [m] (its ends: a little
  /// more, half the along-cell instead of half the across-cell).
  double erosion() const { return erosion_; }

 private:
  class CellTable;
  struct Flood;
  /// Offsets g of a neighbour's footprint centre in the pose's frame, for neighbour heading
  /// cell k + d: a box [gx_lo, gx_hi] x [gy_lo, gy_hi] [m], |g| <= g_max.
  struct OffsetBox {
    int d = 0;
    double gx_lo = 0, gx_hi = 0, gy_lo = 0, gy_hi = 0, g_max = 0;
  };
  std::vector<OffsetBox> make_boxes(int dir, double min_len, double max_len, bool exact) const;
  void expand(const CertificateCell& c, const std::vector<OffsetBox>& boxes,
              std::vector<CertificateCell>* out) const;
  /// expand() for a source box of footprint centres in heading cell k's frame: centre (cu, cv)
  /// [m] from the map origin, half extents hu2 along and hv2 across [m].
  void expand_box(int k, double cu, double cv, double hu2, double hv2,
                  const std::vector<OffsetBox>& boxes, std::vector<CertificateCell>* out) const;
  /// The source boxes of end_cells(): per heading cell k, centre and half extent [m].
  struct EndBox {
    int k = 0;
    double cu = 0, cv = 0, half = 0;
  };
  std::vector<EndBox> end_boxes(const Pose2D& pose, const EndTolerance& tol) const;
  static bool exact_end(const EndTolerance& tol) {
    return !(tol.position > 0.0) && !(tol.heading > 0.0);
  }
  std::uint64_t key(const CertificateCell& c) const;
  std::chrono::steady_clock::time_point deadline_from_now() const;
  /// A table holding `cells`.
  CellTable table_of(const std::vector<CertificateCell>& cells) const;
  /// Expands `c` one step in `dir`: true as soon as a neighbour lies in `stop`; otherwise
  /// appends the neighbours first seen and possibly free to `fresh` (marking them in `f`).
  bool grow(Flood* f, const CertificateCell& c, int dir, const CellTable& stop,
            std::vector<CertificateCell>* fresh) const;
  Point2 centre(const CertificateCell& c) const;  ///< map-frame footprint centre [m]
  /// `end`'s cell and the possibly-free cells of poses that reach it (dir = -1) or are reached
  /// from it (dir = +1) within one step.
  std::vector<CertificateCell> one_step_cells(const CertificateCell& end, int dir) const;
  /// The distinct cells of `cand` that are possibly free (and `*keep`, when given), in order.
  std::vector<CertificateCell> distinct_free(const std::vector<CertificateCell>& cand,
                                             const CertificateCell* keep) const;

  std::shared_ptr<const MapContext> map_;
  RobotModel robot_;
  CertificateParams p_;
  double erosion_ = 0.0, erosion_along_ = 0.0;
  double dtheta_ = 0.0;
  std::unique_ptr<CollisionChecker> eroded_;
  std::vector<OffsetBox> step_fwd_, step_bwd_;
};

}  // namespace ffrs
