// Tests of the independent path checker (bench README "Metric definitions").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "ffrs_core/path_metrics.hpp"

namespace ffrs {
namespace {

constexpr double kDeg = kPi / 180.0;

GridMap make_map(int w, int h, double res, const std::vector<std::pair<int, int>>& blocked = {},
                 Point2 origin = {0.0, 0.0}) {
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(w) * h, 0);
  for (const auto& c : blocked) cells[static_cast<std::size_t>(c.second) * w + c.first] = 1;
  std::string err;
  auto m = GridMap::create(w, h, res, origin, std::move(cells), &err);
  EXPECT_TRUE(m.has_value()) << err;
  return *m;
}

/// Points every `step` [m] of arc length on a left arc of radius r, starting at `p0`.
Path arc_path(Pose2D p0, double r, double step, int n) {
  Path p;
  for (int k = 0; k < n; ++k) {
    const double th = p0.yaw + k * step / r;
    p.push_back({p0.x + r * (std::sin(th) - std::sin(p0.yaw)),
                 p0.y - r * (std::cos(th) - std::cos(p0.yaw)), th});
  }
  return p;
}

Path line_path(double x0, double y0, double yaw, double step, int n) {
  Path p;
  for (int k = 0; k < n; ++k)
    p.push_back({x0 + k * step * std::cos(yaw), y0 + k * step * std::sin(yaw), yaw});
  return p;
}

const Footprint kFp{3.0, 2.0, 0.5};

// ----------------------------------------------------------------------------------- curvature

TEST(PathMetrics, ArcOfRadius5IsJustOverTheLimitAnd52IsNot) {
  const GridMap map = make_map(200, 200, 1.0);
  const Pose2D s{100, 100, 0.0};
  {
    const Path p = arc_path(s, 5.0, 0.5, 40);
    const PathEvaluation e = evaluate_path(map, kFp, 0.2, p, p.front(), p.back());
    ASSERT_FALSE(e.malformed);
    EXPECT_EQ(e.interior_points, 38);
    ASSERT_EQ(e.kappa.size(), 38u);
    // dphi = 0.1 rad over a chord of 10 sin(0.05) m.
    const double expected = 0.1 / (10.0 * std::sin(0.05));
    for (double k : e.kappa) EXPECT_NEAR(k, expected, 1e-9);
    EXPECT_GT(expected, 0.2);
    EXPECT_LT(expected, 0.2005);
    EXPECT_EQ(e.erroneous_points, 38);
    EXPECT_TRUE(e.erroneous);
    // Menger curvature of points on a circle of radius 5 is exactly 1/5: not above 0.2 beyond
    // rounding, so it is not the quantity that fails here.
    EXPECT_NEAR(e.max_menger, 0.2, 1e-9);
    for (double v : e.kappa_variation) EXPECT_LT(v, 1e-9);
    EXPECT_EQ(e.kappa_variation.size(), 37u);
  }
  {
    const Path p = arc_path(s, 5.2, 0.5, 40);
    const PathEvaluation e = evaluate_path(map, kFp, 0.2, p, p.front(), p.back());
    EXPECT_EQ(e.erroneous_points, 0);
    EXPECT_EQ(e.menger_over_points, 0);
    EXPECT_LT(e.max_kappa, 0.2);
    EXPECT_GT(e.max_kappa, 0.19);
    EXPECT_FALSE(e.reverse);
    EXPECT_FALSE(e.collision);
    EXPECT_FALSE(e.erroneous);
  }
}

TEST(PathMetrics, ArcEndsOffByHalfTheStepAngle) {
  // README: an arc sampled every s metres ends off by about s / (2R): 2.8 deg for 0.5 m, 5.1 m.
  const GridMap map = make_map(200, 200, 1.0);
  const Path p = arc_path({100, 100, 0.3}, 5.1, 0.5, 30);
  const PathEvaluation e = evaluate_path(map, kFp, 0.2, p, p.front(), p.back());
  EXPECT_NEAR(e.goal_heading_err_deg, 0.5 / (2 * 5.1) / kDeg, 1e-6);
  EXPECT_NEAR(e.start_heading_err_deg, 0.5 / (2 * 5.1) / kDeg, 1e-6);
  EXPECT_NEAR(e.goal_heading_err_deg, 2.81, 0.01);
}

TEST(PathMetrics, StraightLineHasZeroCurvatureAndHeadingError) {
  const GridMap map = make_map(100, 50, 1.0);
  const Path p = line_path(10, 20, 0.7, 0.5, 61);
  const PathEvaluation e = evaluate_path(map, kFp, 0.2, p, p.front(), p.back());
  ASSERT_FALSE(e.malformed);
  EXPECT_EQ(e.points, 61);
  EXPECT_EQ(e.interior_points, 59);
  for (double k : e.kappa) EXPECT_NEAR(k, 0.0, 1e-12);
  EXPECT_NEAR(e.goal_heading_err_deg, 0.0, 1e-9);
  EXPECT_NEAR(e.start_heading_err_deg, 0.0, 1e-9);
  EXPECT_NEAR(e.length, 30.0, 1e-9);
  EXPECT_NEAR(e.dubins_length, 30.0, 1e-9);
  EXPECT_NEAR(e.length_ratio, 1.0, 1e-9);
  EXPECT_NEAR(e.max_segment, 0.5, 1e-12);
  EXPECT_FALSE(e.erroneous);
  EXPECT_FALSE(e.coarse);
  EXPECT_FALSE(e.pos_err);
}

TEST(PathMetrics, CurvatureDividesByTheIncomingSegment) {
  // kappa_i = dphi_i / |dx_i| with dx_i = x_{i+1} - x_i: the first of the two segments.
  const GridMap map = make_map(50, 50, 1.0);
  const Path p = {{10, 10, 0}, {10.2, 10, 0}, {11.2, 10.0 + std::tan(0.1), 0.1}};
  const PathEvaluation e = evaluate_path(map, kFp, 0.2, p, p.front(), p.back());
  ASSERT_EQ(e.kappa.size(), 1u);
  EXPECT_NEAR(e.kappa[0], 0.1 / 0.2, 1e-12);
  EXPECT_EQ(e.erroneous_points, 1);
  // Menger curvature 4 * area / (a b c) of the same triple.
  const double t = std::tan(0.1);
  const double menger = 4.0 * (0.5 * 0.2 * t) / (0.2 * std::hypot(1.0, t) * std::hypot(1.2, t));
  EXPECT_NEAR(e.max_menger, menger, 1e-12);
  EXPECT_NEAR(menger, 0.166, 1e-3);  // below the limit although kappa_i = 0.5: they differ
  EXPECT_EQ(e.menger_over_points, 0);
  // A 45 deg kink: Menger 2 * 0.25 / (0.5 * sqrt(0.5) * sqrt(1.25)) = 1.26 > 0.2.
  const Path k = {{10, 10, 0}, {10.5, 10, 0}, {11, 10.5, 0}, {11.5, 11, 0}};
  const PathEvaluation ek = evaluate_path(map, kFp, 0.2, k, k.front(), k.back());
  EXPECT_EQ(ek.menger_over_points, 1);
  EXPECT_NEAR(ek.max_menger, 0.5 / (0.5 * std::sqrt(0.5) * std::sqrt(1.25)), 1e-12);
}

TEST(PathMetrics, DuplicatePointIsErroneousNotACrash) {
  const GridMap map = make_map(50, 50, 1.0);
  Path p = line_path(10, 10, 0.0, 0.5, 10);
  p.insert(p.begin() + 5, p[5]);
  const PathEvaluation e = evaluate_path(map, kFp, 0.2, p, p.front(), p.back());
  EXPECT_FALSE(e.malformed);
  EXPECT_EQ(e.erroneous_points, 2);  // both curvatures that use the zero-length segment
  EXPECT_TRUE(std::isinf(e.max_kappa));
  for (double v : e.kappa_variation) EXPECT_TRUE(std::isfinite(v));
  EXPECT_FALSE(e.reverse);
  EXPECT_FALSE(e.collision);
  EXPECT_TRUE(e.erroneous);
}

TEST(PathMetrics, MalformedPaths) {
  const GridMap map = make_map(50, 50, 1.0);
  const Pose2D a{10, 10, 0}, b{20, 10, 0};
  EXPECT_TRUE(evaluate_path(map, kFp, 0.2, Path{}, a, b).malformed);
  EXPECT_TRUE(evaluate_path(map, kFp, 0.2, Path{a}, a, b).malformed);
  EXPECT_TRUE(evaluate_path(map, kFp, 0.2, Path{a, a, a}, a, b).malformed);
  Path nan_path = {a, {NAN, 10, 0}, b};
  const PathEvaluation e = evaluate_path(map, kFp, 0.2, nan_path, a, b);
  EXPECT_TRUE(e.malformed);
  EXPECT_TRUE(e.erroneous);
  EXPECT_FALSE(evaluate_path(map, kFp, 0.2, Path{a, b}, a, b).malformed);
  EXPECT_THROW(evaluate_path(map, kFp, 0.0, Path{a, b}, a, b), std::invalid_argument);
}

// -------------------------------------------------------------- reverse, coarse, position error

TEST(PathMetrics, CuspIsReverse) {
  const GridMap map = make_map(50, 50, 1.0);
  Path p = line_path(10, 10, 0.0, 0.5, 10);                              // to x = 14.5
  for (int k = 1; k < 5; ++k) p.push_back({14.5 - 0.5 * k, 10.0, kPi});  // back, yaw follows
  p[9].yaw = kPi;  // yaw flips at the cusp: every segment agrees with its yaw, only the cusp test
  const PathEvaluation e = evaluate_path(map, kFp, 0.2, p, p.front(), p.back());
  EXPECT_TRUE(e.reverse);
  EXPECT_TRUE(e.erroneous);
  // A 80 deg kink is a huge curvature but not a cusp.
  Path q = line_path(10, 10, 0.0, 0.5, 10);
  q.push_back({14.5 + 0.5 * std::cos(80 * kDeg), 10 + 0.5 * std::sin(80 * kDeg), 80 * kDeg});
  EXPECT_FALSE(evaluate_path(map, kFp, 0.2, q, q.front(), q.back()).reverse);
}

TEST(PathMetrics, SegmentAgainstReportedYawIsReverse) {
  const GridMap map = make_map(50, 50, 1.0);
  Path p = line_path(10, 10, 0.0, 0.5, 10);
  p[4].yaw = kPi;  // driving +x while facing -x: backwards
  EXPECT_TRUE(evaluate_path(map, kFp, 0.2, p, p.front(), p.back()).reverse);
  p[4].yaw = 89 * kDeg;  // within 90 deg: not reverse
  EXPECT_FALSE(evaluate_path(map, kFp, 0.2, p, p.front(), p.back()).reverse);
  p[4].yaw = 91 * kDeg;
  EXPECT_TRUE(evaluate_path(map, kFp, 0.2, p, p.front(), p.back()).reverse);
  p[4].yaw = -kPi / 2 - 2 * kTwoPi + 0.01;  // unwrapped yaw just within 90 deg
  EXPECT_FALSE(evaluate_path(map, kFp, 0.2, p, p.front(), p.back()).reverse);
}

TEST(PathMetrics, LongSegmentIsCoarse) {
  const GridMap map = make_map(50, 50, 1.0);
  Path p = {{10, 10, 0}, {10.5, 10, 0}, {12.5, 10, 0}, {13.0, 10, 0}};
  PathEvaluation e = evaluate_path(map, kFp, 0.2, p, p.front(), p.back());
  EXPECT_TRUE(e.coarse);
  EXPECT_NEAR(e.max_segment, 2.0, 1e-12);
  EXPECT_TRUE(e.erroneous);
  EXPECT_EQ(e.erroneous_points, 0);
  p[2].x = 11.99;  // 1.49 m
  e = evaluate_path(map, kFp, 0.2, p, p.front(), p.back());
  EXPECT_FALSE(e.coarse);
  EXPECT_FALSE(e.erroneous);
}

TEST(PathMetrics, EndingOneMetreShortIsErroneous) {
  const GridMap map = make_map(50, 50, 1.0);
  const Path p = line_path(10, 10, 0.0, 0.5, 21);  // ends at x = 20
  const Pose2D goal{21, 10, 0};
  PathEvaluation e = evaluate_path(map, kFp, 0.2, p, p.front(), goal);
  EXPECT_NEAR(e.goal_pos_err, 1.0, 1e-12);
  EXPECT_NEAR(e.start_pos_err, 0.0, 1e-12);
  EXPECT_TRUE(e.pos_err);
  EXPECT_TRUE(e.erroneous);
  e = evaluate_path(map, kFp, 0.2, p, p.front(), {20.4, 10, 0});
  EXPECT_FALSE(e.pos_err);
  EXPECT_FALSE(e.erroneous);
  e = evaluate_path(map, kFp, 0.2, p, {10, 9.3, 0}, p.back());
  EXPECT_TRUE(e.pos_err);
}

// ------------------------------------------------------------------------------------ collision

TEST(PathMetrics, StraightPathThroughBlockedCell) {
  const GridMap blocked = make_map(40, 20, 1.0, {{20, 10}});
  const GridMap free_map = make_map(40, 20, 1.0);
  const Path p = line_path(5, 10.5, 0.0, 0.5, 61);  // x 5 .. 35
  const PathEvaluation e = evaluate_path(blocked, kFp, 0.2, p, p.front(), p.back());
  EXPECT_TRUE(e.collision);
  EXPECT_TRUE(e.erroneous);
  // Front edge (2.5 m ahead) touches x = 20 when the rear axle is at 17.5, the end of
  // segment 24 (x 17.0 -> 17.5).
  EXPECT_EQ(e.first_collision_segment, 24);
  const PathEvaluation f = evaluate_path(free_map, kFp, 0.2, p, p.front(), p.back());
  EXPECT_FALSE(f.collision);
  EXPECT_EQ(f.first_collision_segment, -1);
  EXPECT_FALSE(f.erroneous);
}

TEST(PathMetrics, CoarseSegmentIsSampledEvery5cm) {
  // A 2.99 m segment whose end poses are both clear of a cell that the footprint passes over.
  // With the 3 m footprint the cell is always covered somewhere, so use a short thin robot.
  const Footprint tiny{0.2, 0.2, 0.1};
  const GridMap map = make_map(40, 20, 1.0, {{20, 10}});
  const Path p = {{19.0, 10.5, 0.0}, {21.99, 10.5, 0.0}, {22.5, 10.5, 0.0}};
  // Ends: x = 19.0 (footprint to 19.1) and x = 21.99 (from 21.89): both outside [20, 21].
  EXPECT_FALSE(footprint_collides(map, tiny, p[0]));
  EXPECT_FALSE(footprint_collides(map, tiny, p[1]));
  EXPECT_TRUE(evaluate_path(map, tiny, 0.2, p, p.front(), p.back()).collision);
}

TEST(PathMetrics, FootprintPokingSidewaysIntoBlockedCell) {
  // Blocked row y in [12, 13] for x in [15, 25]; the robot drives along +x below it.
  std::vector<std::pair<int, int>> cells;
  for (int i = 15; i < 25; ++i) cells.push_back({i, 12});
  const GridMap map = make_map(40, 20, 1.0, cells);
  auto run = [&](double y) {
    const Path p = line_path(5, y, 0.0, 0.5, 61);
    return evaluate_path(map, kFp, 0.2, p, p.front(), p.back());
  };
  // Side edge at y + 1: 12.1 pokes 0.1 m into the row while the rear axle (11.1) is free.
  EXPECT_FALSE(map.blocked(map.cell_x(20), map.cell_y(11.1)));
  EXPECT_TRUE(run(11.1).collision);
  EXPECT_TRUE(run(11.0).collision);    // touching counts as overlap
  EXPECT_FALSE(run(10.99).collision);  // 1 cm gap
  EXPECT_FALSE(run(10.9).collision);
}

TEST(PathMetrics, FootprintLeavingTheMap) {
  const GridMap map = make_map(40, 20, 1.0);
  const Path low = line_path(5, 0.9, 0.0, 0.5, 21);  // side edge at y = -0.1
  EXPECT_TRUE(evaluate_path(map, kFp, 0.2, low, low.front(), low.back()).collision);
  const Path ok = line_path(5, 1.1, 0.0, 0.5, 21);
  EXPECT_FALSE(evaluate_path(map, kFp, 0.2, ok, ok.front(), ok.back()).collision);
  // Rear overhang behind the left border: rear axle at x = 0.4, rear edge at -0.1.
  EXPECT_TRUE(footprint_collides(map, kFp, {0.4, 10, 0.0}));
  EXPECT_FALSE(footprint_collides(map, kFp, {0.6, 10, 0.0}));
  // Front beyond the right border: front edge at 40.1.
  EXPECT_TRUE(footprint_collides(map, kFp, {37.6, 10, 0.0}));
  // Map with an offset origin.
  const GridMap off = make_map(40, 20, 1.0, {}, {-100.0, 50.0});
  EXPECT_FALSE(footprint_collides(off, kFp, {-90, 60, 0.3}));
  EXPECT_TRUE(footprint_collides(off, kFp, {-90, 50.9, 0.0}));
}

TEST(PathMetrics, RotatedFootprintIsExactNotBoundingBox) {
  // 45 deg footprint: a cell near the corner of its bounding box but clear of the rectangle.
  const double res = 0.25;
  const Pose2D pose{10.0, 10.0, 45 * kDeg};
  const double off = kFp.center_offset();
  const double cx = pose.x + off * std::cos(pose.yaw), cy = pose.y + off * std::sin(pose.yaw);
  // Cell [cx+1.4, cx+1.65] x [cy-1.65, cy-1.4]: inside the bbox (half extent 1.77 m), but
  // its nearest corner (cx+1.4, cy-1.4) is 1.98 m from the rectangle's long axis (> 1 m).
  const int i = static_cast<int>(std::floor((cx + 1.4) / res));
  const int j = static_cast<int>(std::floor((cy - 1.65) / res));
  const GridMap map = make_map(80, 80, res, {{i, j}});
  EXPECT_FALSE(footprint_collides(map, kFp, pose));
  // The same cell is hit when the robot faces it.
  EXPECT_TRUE(footprint_collides(map, kFp, {10.0, 10.0, -45 * kDeg}));
}

TEST(PathMetrics, SatAgreesWithDenseSampling) {
  // Reference: points on a 5 mm grid of the rectangle (plus its edges) tested against cells.
  // Sampled hit => exact overlap; exact overlap of a rectangle shrunk by 2 cm => sampled hit.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-1.0, 11.0), uyaw(-kPi, kPi);
  std::vector<std::pair<int, int>> cells;
  std::uniform_int_distribution<int> ci(0, 19);
  for (int k = 0; k < 60; ++k) cells.push_back({ci(rng), ci(rng)});
  const GridMap map = make_map(20, 20, 0.5, cells);
  const Footprint fp{1.6, 1.0, 0.3};
  const Footprint shrunk{fp.length - 0.04, fp.width - 0.04, fp.rear_overhang - 0.02};
  auto sampled = [&](const Pose2D& p) {
    const double c = std::cos(p.yaw), s = std::sin(p.yaw);
    for (double a = -fp.rear_overhang; a <= fp.front() + 1e-12; a += 0.005)
      for (double b = -0.5 * fp.width; b <= 0.5 * fp.width + 1e-12; b += 0.005) {
        const double x = p.x + a * c - b * s, y = p.y + a * s + b * c;
        if (!map.contains(x, y)) return true;
        if (map.blocked(map.cell_x(x), map.cell_y(y))) return true;
      }
    return false;
  };
  int hits = 0;
  for (int t = 0; t < 400; ++t) {
    const Pose2D p{ux(rng), ux(rng), uyaw(rng)};
    const bool exact = footprint_collides(map, fp, p);
    const bool ref = sampled(p);
    if (ref) {
      EXPECT_TRUE(exact) << p.x << " " << p.y << " " << p.yaw;
    }
    if (footprint_collides(map, shrunk, p)) {
      EXPECT_TRUE(ref) << p.x << " " << p.y << " " << p.yaw;
    }
    hits += exact;
  }
  EXPECT_GT(hits, 50);
  EXPECT_LT(hits, 390);
}

// -------------------------------------------------------------------------------- heading error

TEST(PathMetrics, LastSegmentThreeDegreesOff) {
  const GridMap map = make_map(50, 50, 1.0);
  Path p = line_path(10, 10, 0.0, 0.5, 20);
  const Pose2D last = p.back();
  p.push_back({last.x + 0.5 * std::cos(3 * kDeg), last.y + 0.5 * std::sin(3 * kDeg), 0.0});
  const Pose2D goal{p.back().x, p.back().y, 0.0};
  const PathEvaluation e = evaluate_path(map, kFp, 0.2, p, p.front(), goal);
  EXPECT_NEAR(e.goal_heading_err_deg, 3.0, 1e-9);
  EXPECT_NEAR(e.start_heading_err_deg, 0.0, 1e-9);
  // Same against a goal yaw expressed as 3 deg + 2 pi, and on the other side.
  EXPECT_NEAR(evaluate_path(map, kFp, 0.2, p, p.front(), {goal.x, goal.y, 6 * kDeg + kTwoPi})
                  .goal_heading_err_deg,
              3.0, 1e-9);
  const PathEvaluation s = evaluate_path(map, kFp, 0.2, p, {10, 10, -3 * kDeg}, goal);
  EXPECT_NEAR(s.start_heading_err_deg, 3.0, 1e-9);
}

// ---------------------------------------------------------------------------------------- Dubins

/// Integrates a Dubins word from `a` exactly (arcs in closed form).
Pose2D integrate(const Pose2D& a, const CheckerDubinsPath& d, double r) {
  Pose2D p = a;
  for (int k = 0; k < 3; ++k) {
    const double s = d.seg[k];
    if (d.word[k] == 'S') {
      p.x += s * std::cos(p.yaw);
      p.y += s * std::sin(p.yaw);
    } else {
      const double sign = d.word[k] == 'L' ? 1.0 : -1.0;
      const double th = p.yaw + sign * s / r;
      p.x += sign * r * (std::sin(th) - std::sin(p.yaw));
      p.y -= sign * r * (std::cos(th) - std::cos(p.yaw));
      p.yaw = th;
    }
  }
  return p;
}

/// Reference lengths from the closed-form word formulas of Shkel & Lumelsky (normalised frame),
/// written independently of the geometric construction in path_metrics.cpp.
double algebraic_dubins(const Pose2D& s, const Pose2D& g, double r) {
  const double dx = g.x - s.x, dy = g.y - s.y;
  const double d = std::hypot(dx, dy) / r;
  const double th = std::atan2(dy, dx);
  const double a = mod2pi(s.yaw - th), b = mod2pi(g.yaw - th);
  const double sa = std::sin(a), sb = std::sin(b), ca = std::cos(a), cb = std::cos(b);
  const double cab = std::cos(a - b);
  double best = INFINITY;
  auto take = [&](double t, double p, double q) {
    if (std::isfinite(t + p + q)) best = std::min(best, t + p + q);
  };
  double p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb);  // LSL
  if (p2 >= 0) {
    const double tmp = std::atan2(cb - ca, d + sa - sb);
    take(mod2pi(tmp - a), std::sqrt(p2), mod2pi(b - tmp));
  }
  p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa);  // RSR
  if (p2 >= 0) {
    const double tmp = std::atan2(ca - cb, d - sa + sb);
    take(mod2pi(a - tmp), std::sqrt(p2), mod2pi(tmp - b));
  }
  p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb);  // LSR
  if (p2 >= 0) {
    const double p = std::sqrt(p2);
    const double tmp = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
    take(mod2pi(tmp - a), p, mod2pi(tmp - b));
  }
  p2 = -2 + d * d + 2 * cab - 2 * d * (sa + sb);  // RSL
  if (p2 >= 0) {
    const double p = std::sqrt(p2);
    const double tmp = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
    take(mod2pi(a - tmp), p, mod2pi(b - tmp));
  }
  double c = (6 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8;  // RLR
  if (std::fabs(c) <= 1) {
    const double p = mod2pi(kTwoPi - std::acos(c));
    const double t = mod2pi(a - std::atan2(ca - cb, d - sa + sb) + p / 2);
    take(t, p, mod2pi(a - b - t + p));
  }
  c = (6 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8;  // LRL
  if (std::fabs(c) <= 1) {
    const double p = mod2pi(kTwoPi - std::acos(c));
    const double t = mod2pi(-a - std::atan2(ca - cb, d + sa - sb) + p / 2);
    take(t, p, mod2pi(b - a - t + p));
  }
  return best * r;
}

TEST(CheckerDubins, HandComputedCases) {
  const double r = 5.0;
  EXPECT_NEAR(checker_dubins_length({0, 0, 0}, {12, 0, 0}, r), 12.0, 1e-12);
  EXPECT_NEAR(checker_dubins_length({3, -4, 1.0},
                                    {3 + 20 * std::cos(1.0), -4 + 20 * std::sin(1.0), 1.0}, r),
              20.0, 1e-9);
  // Pure half-turns to the left and to the right.
  EXPECT_NEAR(checker_dubins_length({0, 0, 0}, {0, 2 * r, kPi}, r), kPi * r, 1e-9);
  EXPECT_NEAR(checker_dubins_length({0, 0, 0}, {0, -2 * r, kPi}, r), kPi * r, 1e-9);
  // Quarter turn, then quarter turn followed by 3 m straight.
  EXPECT_NEAR(checker_dubins_length({0, 0, 0}, {r, r, kPi / 2}, r), kPi * r / 2, 1e-9);
  EXPECT_NEAR(checker_dubins_length({0, 0, 0}, {r, r + 3, kPi / 2}, r), kPi * r / 2 + 3, 1e-9);
  // Left quarter turn + straight + right quarter turn (LSR): r pi/2 + 4 + r pi/2.
  EXPECT_NEAR(checker_dubins_length({0, 0, 0}, {2 * r, 2 * r + 4, 0}, r), kPi * r + 4, 1e-9);
  // Goals straight ahead at any heading: rounding must not turn a zero arc into a full loop.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-kPi, kPi), dist(0.1, 80.0), pos(-50.0, 50.0);
  for (int k = 0; k < 2000; ++k) {
    const Pose2D a{pos(rng), pos(rng), u(rng)};
    const double d = dist(rng);
    const Pose2D b{a.x + d * std::cos(a.yaw), a.y + d * std::sin(a.yaw), a.yaw};
    ASSERT_NEAR(checker_dubins_length(a, b, r), d, 1e-6) << a.x << " " << a.y << " " << a.yaw;
  }
  // Invalid radius.
  EXPECT_TRUE(std::isnan(checker_dubins_length({0, 0, 0}, {1, 1, 0}, 0.0)));
}

TEST(CheckerDubins, IntegratedWordReachesGoalAndMatchesAlgebraicFormulas) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pos(-30.0, 30.0), yaw(-kPi, kPi), small(-6.0, 6.0);
  const double r = 5.0;
  for (int t = 0; t < 4000; ++t) {
    const bool near = t % 2 == 0;  // half of the cases within the CCC range (d < 4 r)
    const Pose2D a{pos(rng), pos(rng), yaw(rng)};
    const Pose2D b{near ? a.x + small(rng) : pos(rng), near ? a.y + small(rng) : pos(rng),
                   yaw(rng)};
    const CheckerDubinsPath d = checker_dubins_shortest(a, b, r);
    ASSERT_TRUE(d.valid);
    const Pose2D e = integrate(a, d, r);
    EXPECT_NEAR(e.x, b.x, 1e-6) << d.word;
    EXPECT_NEAR(e.y, b.y, 1e-6) << d.word;
    EXPECT_NEAR(normalize_angle(e.yaw - b.yaw), 0.0, 1e-6) << d.word;
    for (double s : d.seg) EXPECT_GE(s, 0.0);
    EXPECT_GE(d.length(), std::hypot(b.x - a.x, b.y - a.y) - 1e-9);
    EXPECT_NEAR(d.length(), algebraic_dubins(a, b, r), 1e-6) << d.word;
  }
}

// ---------------------------------------------------------------------------------- aggregation

TEST(PathMetricsStats, KnownValues) {
  const Stats s = compute_stats({4.0, 1.0, 3.0, 2.0, NAN});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population std
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.p50, 2.5);
  EXPECT_NEAR(s.p90, 3.7, 1e-12);   // rank 2.7
  EXPECT_NEAR(s.p99, 3.97, 1e-12);  // rank 2.97
  const Stats one = compute_stats({7.0});
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.p99, 7.0);
  EXPECT_DOUBLE_EQ(one.std, 0.0);
  const Stats none = compute_stats({});
  EXPECT_EQ(none.n, 0u);
  EXPECT_DOUBLE_EQ(none.mean, 0.0);
  std::vector<double> v;
  for (int k = 0; k <= 100; ++k) v.push_back(k);
  const Stats h = compute_stats(v);
  EXPECT_DOUBLE_EQ(h.p90, 90.0);
  EXPECT_DOUBLE_EQ(h.p99, 99.0);
  EXPECT_DOUBLE_EQ(h.p50, 50.0);
}

TEST(PathMetricsStats, AccumulatorCountsAndTables) {
  const GridMap map = make_map(60, 40, 1.0, {{30, 20}});
  const Path good = line_path(5, 10.5, 0.0, 0.5, 41);  // 20 m, free
  Path coarse = line_path(5, 15.5, 0.0, 0.5, 41);
  coarse.erase(coarse.begin() + 10, coarse.begin() + 14);  // one 2.5 m segment
  const Path hit = line_path(20, 20.5, 0.0, 0.5, 41);      // through cell (30, 20)
  Path cusp = line_path(5, 30.5, 0.0, 0.5, 11);
  cusp.push_back({9.5, 30.5, kPi});

  const PathEvaluation eg = evaluate_path(map, kFp, 0.2, good, good.front(), good.back());
  const PathEvaluation ec = evaluate_path(map, kFp, 0.2, coarse, coarse.front(), coarse.back());
  const PathEvaluation eh = evaluate_path(map, kFp, 0.2, hit, hit.front(), hit.back());
  const PathEvaluation er = evaluate_path(map, kFp, 0.2, cusp, cusp.front(), {20, 20, 0});
  const PathEvaluation em = evaluate_path(map, kFp, 0.2, Path{good[0]}, good[0], good[1]);
  ASSERT_FALSE(eg.erroneous);
  ASSERT_TRUE(ec.coarse && ec.erroneous);
  ASSERT_TRUE(eh.collision && eh.erroneous);
  ASSERT_TRUE(er.reverse && er.pos_err);
  ASSERT_TRUE(em.malformed);

  RunAccumulator acc(0.2);
  acc.add(&eg, 10.0);
  acc.add(&ec, 20.0);
  acc.add(nullptr, 1000.0);
  acc.add(&eh, 30.0);
  acc.add(&er, 40.0);
  acc.add(&em, 50.0);
  acc.add(nullptr, 1000.0);
  acc.add(&eg, 10.0);
  const RunSummary s = acc.summary();
  EXPECT_EQ(s.queries, 8u);
  EXPECT_EQ(s.successes, 6u);
  EXPECT_EQ(s.erroneous_paths, 4u);
  EXPECT_EQ(s.valid_paths, 2u);
  EXPECT_EQ(s.collision_paths, 1u);
  EXPECT_EQ(s.reverse_paths, 1u);
  EXPECT_EQ(s.coarse_paths, 1u);
  EXPECT_EQ(s.pos_err_paths, 1u);
  EXPECT_EQ(s.malformed_paths, 1u);
  EXPECT_EQ(s.total_points, 41u + 37u + 41u + 12u + 41u);
  EXPECT_EQ(s.interior_points, 39u + 35u + 39u + 10u + 39u);
  EXPECT_EQ(s.erroneous_points, static_cast<std::size_t>(er.erroneous_points));
  EXPECT_EQ(s.time_ms.n, 8u);
  EXPECT_DOUBLE_EQ(s.time_ms.mean, 2160.0 / 8.0);
  EXPECT_DOUBLE_EQ(s.time_ms.max, 1000.0);
  EXPECT_EQ(s.time_ms_successes.n, 6u);
  EXPECT_DOUBLE_EQ(s.time_ms_successes.mean, 160.0 / 6.0);
  EXPECT_EQ(s.goal_heading_err_deg.n, 5u);  // malformed excluded
  EXPECT_EQ(s.path_length_m.n, 5u);
  EXPECT_NEAR(s.length_ratio.p50, 1.0, 1e-9);

  const std::string table = format_table1(s, "unit run");
  EXPECT_NE(table.find("unit run"), std::string::npos);
  EXPECT_NE(table.find("6 (75.0 % of queries)"), std::string::npos) << table;
  EXPECT_NE(table.find("2 (25.0 % of queries)"), std::string::npos) << table;
  EXPECT_NE(table.find("4 (66.7 % of returned)"), std::string::npos) << table;
  EXPECT_NE(table.find("270.00 +- "), std::string::npos) << table;
  EXPECT_NE(table.find("1000.00"), std::string::npos) << table;
  EXPECT_NE(table.find("difference from target angle [deg]"), std::string::npos);

  const std::string json = summary_json(s, "unit \"run\"");
  EXPECT_NE(json.find("\"label\": \"unit \\\"run\\\"\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"queries\": 8,"), std::string::npos);
  EXPECT_NE(json.find("\"successes\": 6,"), std::string::npos);
  EXPECT_NE(json.find("\"success_pct\": 75,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"erroneous_paths\": 4,"), std::string::npos);
  EXPECT_NE(json.find("\"collision_paths\": 1,"), std::string::npos);
  EXPECT_NE(json.find("\"time_ms\": {\"n\": 8, \"mean\": 270,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"malformed_paths\": 1,"), std::string::npos);
  EXPECT_EQ(json.find("inf"), std::string::npos);
  EXPECT_EQ(json.find("nan"), std::string::npos);
}

TEST(PathMetricsStats, EmptyRunIsWellFormed) {
  RunAccumulator acc;
  acc.add(nullptr, 5.0);
  const RunSummary s = acc.summary();
  EXPECT_EQ(s.successes, 0u);
  const std::string json = summary_json(s, "empty");
  EXPECT_NE(json.find("\"curvature_variation\": {\"n\": 0, \"mean\": null"), std::string::npos)
      << json;
  EXPECT_NE(format_table1(s, "empty").find("n/a"), std::string::npos);
}

}  // namespace
}  // namespace ffrs
