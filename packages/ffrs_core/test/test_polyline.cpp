// The one discrete curvature, Menger curvature and arc length (polyline.hpp), on points and on
// paths.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ffrs_core/polyline.hpp"

namespace ffrs {
namespace {

TEST(Polyline, PointsAndPathsAgree) {
  const std::vector<Point2> pts = {{0, 0}, {2, 0}, {2, -1}, {3, -1}};
  const Path path = {{0, 0, 0.3}, {2, 0, -1.0}, {2, -1, 2.0}, {3, -1, 0.0}};  // yaw ignored
  EXPECT_EQ(discrete_curvature(pts), discrete_curvature(path));
  EXPECT_EQ(cumulative_arc_length(pts), cumulative_arc_length(path));
  EXPECT_EQ(cumulative_arc_length(pts), (std::vector<double>{0.0, 2.0, 3.0, 4.0}));
  EXPECT_EQ(polyline_length(pts), 4.0);
  EXPECT_EQ(polyline_length(path), cumulative_arc_length(path).back());
  // 90 deg right turn after a 2 m segment: (pi/2) / 2 [1/m].
  EXPECT_NEAR(discrete_curvature(pts)[1], 0.25 * kPi, 1e-12);
}

TEST(Polyline, DegenerateSegmentOnEitherSideIsInfinite) {
  const auto k = discrete_curvature(std::vector<Point2>{{0, 0}, {1, 0}, {1, 0}, {2, 0}});
  EXPECT_EQ(k[0], 0.0);
  EXPECT_TRUE(std::isinf(k[1]));  // next segment degenerate
  EXPECT_TRUE(std::isinf(k[2]));  // previous segment degenerate
  EXPECT_EQ(k[3], 0.0);
}

TEST(Polyline, MengerCurvatureIsOneOverTheCircumradius) {
  // Points on a circle of radius 5 m: every interior point has Menger curvature 0.2 1/m.
  Path arc;
  for (int k = 0; k < 8; ++k) arc.push_back({5.0 * std::cos(0.3 * k), 5.0 * std::sin(0.3 * k), 0});
  const auto m = menger_curvature(arc);
  ASSERT_EQ(m.size(), arc.size());
  EXPECT_EQ(m.front(), 0.0);
  EXPECT_EQ(m.back(), 0.0);
  for (std::size_t i = 1; i + 1 < m.size(); ++i) EXPECT_NEAR(m[i], 0.2, 1e-12) << i;
  // Straight: 0; a duplicated point or a reversal onto the previous point: +infinity.
  EXPECT_EQ(menger_curvature(Path{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}})[1], 0.0);
  EXPECT_TRUE(std::isinf(menger_curvature(Path{{0, 0, 0}, {1, 0, 0}, {1, 0, 0}})[1]));
  EXPECT_TRUE(std::isinf(menger_curvature(Path{{0, 0, 0}, {1, 0, 0}, {0, 0, 0}})[1]));
}

TEST(Polyline, ShortInputs) {
  EXPECT_TRUE(discrete_curvature(std::vector<Point2>{}).empty());
  EXPECT_EQ(discrete_curvature(std::vector<Point2>{{0, 0}, {1, 1}}),
            (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(polyline_length(Path{}), 0.0);
  EXPECT_EQ(polyline_length(Path{{1, 1, 0}}), 0.0);
}

}  // namespace
}  // namespace ffrs
