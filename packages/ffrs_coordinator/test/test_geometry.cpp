// Rectangle overlap (SAT), arc-length lookups and rasterizing a rectangle into a grid.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ffrs_coordinator/geometry.hpp"

namespace fc = ffrs::coordinator;
using ffrs::Footprint;
using ffrs::Path;
using ffrs::Point2;
using ffrs::Pose2D;

namespace {

// Brute force: a dense grid of points of `a` inside `b` (or the corners) -> overlap.
bool sampled_overlap(const fc::OrientedRect& a, const fc::OrientedRect& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  const int n = 60;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double u = -a.half_length + 2 * a.half_length * i / n;
      const double v = -a.half_width + 2 * a.half_width * j / n;
      const Point2 p{a.center.x + u * c - v * s, a.center.y + u * s + v * c};
      if (fc::rect_contains(b, p)) return true;
    }
  }
  return false;
}

}  // namespace

TEST(Geometry, FootprintRectAroundRearAxle) {
  Footprint f;  // 3 x 2, overhang 0.5
  const fc::OrientedRect r = fc::footprint_rect(f, {10.0, 5.0, ffrs::kPi / 2}, 0.25);
  EXPECT_NEAR(r.center.x, 10.0, 1e-12);
  EXPECT_NEAR(r.center.y, 6.0, 1e-12);  // 1.0 m ahead of the rear axle
  EXPECT_DOUBLE_EQ(r.half_length, 1.75);
  EXPECT_DOUBLE_EQ(r.half_width, 1.25);
  const auto cs = fc::corners(r);
  ASSERT_EQ(cs.size(), 4u);
  double ymin = 1e9, ymax = -1e9;
  for (const Point2& p : cs) {
    ymin = std::min(ymin, p.y);
    ymax = std::max(ymax, p.y);
  }
  EXPECT_NEAR(ymin, 5.0 - 0.5 - 0.25, 1e-12);
  EXPECT_NEAR(ymax, 5.0 + 2.5 + 0.25, 1e-12);
}

TEST(Geometry, SatSeparationOfAxisAlignedAndRotated) {
  const fc::OrientedRect a{{0, 0}, 0.0, 1.5, 1.0};
  EXPECT_NEAR(fc::rect_separation(a, {{5, 0}, 0.0, 1.5, 1.0}), 2.0, 1e-12);
  EXPECT_FALSE(fc::rects_overlap(a, {{5, 0}, 0.0, 1.5, 1.0}));
  EXPECT_TRUE(fc::rects_overlap(a, {{3, 0}, 0.0, 1.5, 1.0}));  // touching counts
  EXPECT_TRUE(fc::rects_overlap(a, {{2.9, 1.9}, 0.0, 1.5, 1.0}));
  // A diamond whose corner points at a's right edge: circle tests would be ambiguous here.
  const double h = std::sqrt(2.0);
  EXPECT_FALSE(fc::rects_overlap(a, {{1.5 + h + 0.01, 0}, ffrs::kPi / 4, 1.0, 1.0}));
  EXPECT_TRUE(fc::rects_overlap(a, {{1.5 + h - 0.01, 0}, ffrs::kPi / 4, 1.0, 1.0}));
  // Corner-to-corner along the diagonal: the axis-aligned bounding boxes overlap, the
  // rectangles do not.
  const fc::OrientedRect b{{2.6, 2.6}, ffrs::kPi / 4, 1.5, 0.2};
  EXPECT_FALSE(fc::rects_overlap(a, b));
}

TEST(Geometry, SatAgreesWithSampling) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-4, 4), yaw(-3.2, 3.2), half(0.2, 2.0);
  int overlaps = 0;
  for (int k = 0; k < 400; ++k) {
    const fc::OrientedRect a{{pos(rng), pos(rng)}, yaw(rng), half(rng), half(rng)};
    const fc::OrientedRect b{{pos(rng), pos(rng)}, yaw(rng), half(rng), half(rng)};
    const bool sat = fc::rects_overlap(a, b);
    const bool sampled = sampled_overlap(a, b) || sampled_overlap(b, a);
    const double sep = fc::rect_separation(a, b);
    // Sampling can only miss overlaps thinner than its spacing.
    if (std::abs(sep) > 0.1) {
      EXPECT_EQ(sat, sampled) << "case " << k << " sep " << sep;
    }
    overlaps += sat;
  }
  EXPECT_GT(overlaps, 50);
  EXPECT_LT(overlaps, 350);
}

TEST(Geometry, PoseAtInterpolatesAndClamps) {
  Path p{{0, 0, 0}, {1, 0, 0}, {2, 0, ffrs::kPi / 4}, {3, 1, ffrs::kPi / 4}};
  const auto s = fc::arc_lengths(p);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_NEAR(s.back(), 2.0 + std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(fc::path_length(p), s.back(), 1e-12);
  Pose2D q = fc::pose_at(p, s, 0.5);
  EXPECT_NEAR(q.x, 0.5, 1e-12);
  EXPECT_NEAR(q.yaw, 0.0, 1e-12);
  q = fc::pose_at(p, s, 2.0);  // exactly at a point: its stored yaw
  EXPECT_NEAR(q.x, 2.0, 1e-12);
  EXPECT_NEAR(q.yaw, ffrs::kPi / 4, 1e-12);
  q = fc::pose_at(p, s, 2.0 + std::sqrt(2.0) / 2);
  EXPECT_NEAR(q.x, 2.5, 1e-12);
  EXPECT_NEAR(q.y, 0.5, 1e-12);
  q = fc::pose_at(p, s, 100.0);
  EXPECT_DOUBLE_EQ(q.x, 3.0);
  q = fc::pose_at(p, s, -1.0);
  EXPECT_DOUBLE_EQ(q.x, 0.0);
  // A monotone sweep with a hint gives the same poses.
  std::size_t hint = 0;
  for (double t = 0; t < 3.5; t += 0.07) {
    const Pose2D a = fc::pose_at(p, s, t), b = fc::pose_at(p, s, t, &hint);
    EXPECT_DOUBLE_EQ(a.x, b.x);
    EXPECT_DOUBLE_EQ(a.y, b.y);
  }
  EXPECT_EQ(fc::index_at_or_before(s, 1.5), 1u);
  EXPECT_EQ(fc::index_at_or_before(s, 2.0), 2u);
  EXPECT_EQ(fc::index_at_or_before(s, -3.0), 0u);
  EXPECT_EQ(fc::index_at_or_before(s, 99.0), 3u);
}

TEST(Geometry, BlockRectMarksExactlyTheOverlappedCells) {
  std::string err;
  auto g = ffrs::GridMap::create(20, 20, 1.0, {0, 0}, std::vector<std::uint8_t>(400, 0), &err);
  ASSERT_TRUE(g) << err;
  // Axis-aligned 3 x 2 rectangle covering [5.2, 8.2] x [4.5, 6.5].
  const fc::OrientedRect r{{6.7, 5.5}, 0.0, 1.5, 1.0};
  auto b = fc::block_rect(*g, r, &err);
  ASSERT_TRUE(b) << err;
  int count = 0;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) count += b->blocked(i, j);
  EXPECT_EQ(count, 4 * 3);  // columns 5..8, rows 4..6
  EXPECT_TRUE(b->blocked(5, 4));
  EXPECT_TRUE(b->blocked(8, 6));
  EXPECT_FALSE(b->blocked(9, 5));
  EXPECT_FALSE(b->blocked(6, 7));
  EXPECT_FALSE(g->blocked(6, 5));  // the original is untouched
  // line_free sees the block.
  EXPECT_FALSE(fc::line_free(*b, {1, 5}, {15, 5}));
  EXPECT_TRUE(fc::line_free(*b, {1, 10}, {15, 10}));
}
