#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ffrs_core/collision_checker.hpp"
#include "ffrs_core/dubins.hpp"
#include "test_util.hpp"

namespace ffrs {
namespace {

TEST(GridMap, RejectsBadInput) {
  std::string err;
  EXPECT_FALSE(GridMap::create(0, 5, 1.0, {0, 0}, {}, &err));
  EXPECT_NE(err.find("positive"), std::string::npos);
  EXPECT_FALSE(GridMap::create(2, 2, std::nan(""), {0, 0}, std::vector<std::uint8_t>(4), &err));
  EXPECT_NE(err.find("resolution"), std::string::npos);
  EXPECT_FALSE(GridMap::create(2, 2, 1.0, {0, 0}, std::vector<std::uint8_t>(3), &err));
  EXPECT_NE(err.find("expected"), std::string::npos);
  EXPECT_FALSE(GridMap::create(100000, 100000, 1.0, {0, 0}, {}, &err));
  EXPECT_NE(err.find("limit"), std::string::npos);
  EXPECT_TRUE(GridMap::create(2, 2, 0.5, {1, 2}, std::vector<std::uint8_t>(4), &err));
  // Cell edges outside [1 mm, 1 km] and origins beyond 1e7 m (index overflow guards).
  const std::vector<std::uint8_t> four(4);
  EXPECT_FALSE(GridMap::create(2, 2, 1e-320, {1e308, 1e308}, four, &err));
  EXPECT_NE(err.find("resolution"), std::string::npos) << err;
  EXPECT_FALSE(GridMap::create(2, 2, 5e-4, {0, 0}, four, &err));
  EXPECT_FALSE(GridMap::create(2, 2, 2e3, {0, 0}, four, &err));
  EXPECT_FALSE(GridMap::create(2, 2, 1.0, {0, -2e7}, four, &err));
  EXPECT_NE(err.find("origin"), std::string::npos) << err;
  EXPECT_TRUE(GridMap::create(2, 2, 1e-3, {-1e7, 1e7}, four, &err)) << err;
  EXPECT_TRUE(GridMap::create(2, 2, 1e3, {0, 0}, four, &err)) << err;
}

TEST(DistanceField, MatchesBruteForce) {
  std::mt19937 rng(7);
  std::vector<std::array<int, 4>> blocks;
  for (int k = 0; k < 12; ++k) {
    const int i = rng() % 40, j = rng() % 30;
    blocks.push_back({i, i + static_cast<int>(rng() % 3), j, j + static_cast<int>(rng() % 3)});
  }
  const GridMap g = test::make_grid(40, 30, 0.5, blocks);
  const DistanceField df(g);
  for (int j = 0; j < 30; ++j) {
    for (int i = 0; i < 40; ++i) {
      double best = 1e9;
      for (int b = -1; b <= 30; ++b)
        for (int a = -1; a <= 40; ++a)
          if (g.blocked(a, b)) best = std::min(best, 0.5 * std::hypot(a - i, b - j));
      ASSERT_NEAR(df.distance(i, j), best, 1e-4) << i << "," << j;
      const Point2 o = df.nearest_obstacle(i, j);
      const Point2 c = g.cell_center(i, j);
      ASSERT_NEAR(std::hypot(o.x - c.x, o.y - c.y), best, 1e-4);
    }
  }
}

// Brute-force reference: sample the footprint rectangle densely and test the cells.
bool brute_free(const GridMap& g, const Footprint& f, double margin, double x, double y,
                double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const int n = 60;
  for (int a = 0; a <= n; ++a) {
    for (int b = 0; b <= n; ++b) {
      const double u = -f.rear_overhang - margin + (f.length + 2 * margin) * a / n;
      const double v = -0.5 * f.width - margin + (f.width + 2 * margin) * b / n;
      const double px = x + c * u - s * v, py = y + s * u + c * v;
      if (!g.contains(px, py) || g.blocked(g.cell_x(px), g.cell_y(py))) return false;
    }
  }
  return true;
}

TEST(CollisionChecker, AgreesWithDenseSampling) {
  const GridMap g = test::make_grid(30, 30, 1.0, {{10, 12, 10, 11}, {20, 20, 5, 25}});
  auto ctx = test::make_context(g);
  const Footprint f;
  const CollisionChecker cc(ctx, f, 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.0, 30.0), uyaw(-kPi, kPi);
  int disagreements = 0, collisions = 0;
  for (int k = 0; k < 3000; ++k) {
    const double x = ux(rng), y = ux(rng), yaw = uyaw(rng);
    const bool exact = cc.pose_free(x, y, yaw);
    const bool dense = brute_free(g, f, 0.0, x, y, yaw);
    collisions += !exact;
    // Dense sampling can miss a corner touching a cell, never the reverse.
    if (exact && !dense) ++disagreements;
    if (!exact && dense) {
      // Must be a near-touch: shrinking by 3 cm must free it.
      const CollisionChecker shrunk(
          ctx, Footprint{f.length - 0.06, f.width - 0.06, f.rear_overhang - 0.03}, 0.0);
      if (shrunk.pose_free(x, y, yaw)) continue;
      ++disagreements;
    }
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(collisions, 300);
}

TEST(CollisionChecker, SideOverlapAndMapEdge) {
  // Blocked column at i = 10 (x in [10, 11]).
  auto ctx = test::make_context(test::make_grid(20, 20, 1.0, {{10, 10, 0, 19}}));
  const CollisionChecker cc(ctx, Footprint{}, 0.0);
  // Heading +y, the right side of the robot at x + 1.0: touching x = 10 at x = 9.0.
  EXPECT_TRUE(cc.pose_free(8.9, 5.0, kPi / 2));
  EXPECT_FALSE(cc.pose_free(9.1, 5.0, kPi / 2));
  const CollisionChecker inflated(ctx, Footprint{}, 0.15);
  EXPECT_FALSE(inflated.pose_free(8.9, 5.0, kPi / 2));
  // Front edge 2.5 m ahead leaves the map at y = 20.
  EXPECT_TRUE(cc.pose_free(3.0, 17.4, kPi / 2));
  EXPECT_FALSE(cc.pose_free(3.0, 17.6, kPi / 2));
  // Segment check finds the obstacle between free ends.
  EXPECT_FALSE(cc.segment_free({3.0, 5.0}, {17.0, 5.0}, 0.05));
  EXPECT_TRUE(cc.segment_free({3.0, 3.0}, {3.0, 12.0}, 0.05));
}

TEST(CollisionChecker, CornerRadiusOfTheInflatedFootprint) {
  auto ctx = test::make_context(test::make_grid(10, 10, 1.0));
  // Defaults 3 m x 2 m, rear overhang 0.5 m: the front corners are 2.5 m ahead, 1 m aside.
  EXPECT_NEAR(CollisionChecker(ctx, Footprint{}, 0.0).corner_radius(), std::hypot(2.5, 1.0), 1e-12);
  EXPECT_NEAR(CollisionChecker(ctx, Footprint{}, 0.15).corner_radius(), std::hypot(2.65, 1.15),
              1e-12);
  // A long rear overhang puts the far corners behind the axle.
  EXPECT_NEAR(CollisionChecker(ctx, Footprint{4.0, 2.0, 3.5}, 0.0).corner_radius(),
              std::hypot(3.5, 1.0), 1e-12);
}

// The search skips the sample checks of every primitive from a state whose clearance bound
// exceeds the primitive's point sweep: the bound must be conservative.
TEST(CollisionChecker, ClearanceBoundIsConservative) {
  const GridMap g =
      test::make_grid(60, 40, 1.0, {{10, 12, 10, 11}, {30, 31, 0, 25}, {45, 50, 20, 24}});
  auto ctx = test::make_context(g);
  const double margin = 0.15;
  const CollisionChecker cc(ctx, Footprint{}, margin);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.0, 60.0), uy(0.0, 40.0), uyaw(-kPi, kPi), u01(0, 1);
  int positive = 0, arcs = 0;
  for (int k = 0; k < 4000; ++k) {
    const Pose2D q{ux(rng), uy(rng), uyaw(rng)};
    const double b = cc.clearance_bound(q.x, q.y, std::cos(q.yaw), std::sin(q.yaw));
    // The checker's own pose test reports the same bound when its distance-field stage decides.
    double reported = -1.0;
    const bool free = cc.pose_free_clearance(q.x, q.y, std::cos(q.yaw), std::sin(q.yaw), &reported);
    ASSERT_EQ(free, cc.pose_free(q));
    ASSERT_NEAR(reported, std::max(b, 0.0), 1e-9);
    if (b <= 0.0) continue;
    ++positive;
    ASSERT_TRUE(cc.pose_free(q)) << q.x << " " << q.y << " " << q.yaw;
    // Clearance b: the footprint grown by 0.7 b on every side (corners 0.99 b out) is free too.
    const CollisionChecker grown(ctx, Footprint{}, margin + 0.7 * b);
    ASSERT_TRUE(grown.pose_free(q)) << q.x << " " << q.y << " " << q.yaw << " b " << b;
    // Any arc whose point sweep L (1 + |kappa| r) stays below b is free at every pose.
    const double kappa = (2.0 * u01(rng) - 1.0) * 0.2;
    const double len = 0.999 * b / (1.0 + std::abs(kappa) * cc.corner_radius());
    for (int s = 1; s <= 40; ++s) {
      ASSERT_TRUE(cc.pose_free(propagate(q, kappa, len * s / 40.0)))
          << q.x << " " << q.y << " " << q.yaw << " kappa " << kappa << " len " << len;
    }
    ++arcs;
  }
  // The bound is useful: it clears a fair share of random poses on this sparse map.
  EXPECT_GT(positive, 1000);
  EXPECT_EQ(arcs, positive);
  // And it is never positive where the footprint collides or leaves the map.
  EXPECT_LE(cc.clearance_bound(11.0, 10.5, 1.0, 0.0), 0.0);
  EXPECT_LE(cc.clearance_bound(59.5, 20.0, 1.0, 0.0), 0.0);
}

}  // namespace
}  // namespace ffrs
