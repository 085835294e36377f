#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "ffrs_core/dubins.hpp"

namespace ffrs {
namespace {

Pose2D end_of(const Pose2D& a, const DubinsPath& d) {
  Pose2D q = a;
  for (const ArcSegment& s : d.segments()) q = propagate(q, s.kappa, s.length);
  return q;
}

TEST(Dubins, EveryWordReachesTheGoal) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-30, 30), th(-kPi, kPi);
  for (int k = 0; k < 2000; ++k) {
    const Pose2D a{u(rng), u(rng), th(rng)}, b{u(rng), u(rng), th(rng)};
    std::array<DubinsPath, 6> all{};
    const int n = dubins_all(a, b, 5.0, &all);
    ASSERT_GE(n, 1);
    for (int i = 0; i < n; ++i) {
      const Pose2D e = end_of(a, all[i]);
      ASSERT_NEAR(e.x, b.x, 1e-6);
      ASSERT_NEAR(e.y, b.y, 1e-6);
      ASSERT_NEAR(std::abs(normalize_angle(e.yaw - b.yaw)), 0.0, 1e-6);
      if (i > 0) {
        ASSERT_LE(all[i - 1].length(), all[i].length());
      }
    }
    ASSERT_NEAR(dubins_distance(a, b, 5.0), all[0].length(), 1e-9);
    // Never shorter than the straight line.
    ASSERT_GE(all[0].length() + 1e-9, std::hypot(b.x - a.x, b.y - a.y));
  }
}

TEST(Dubins, KnownLengths) {
  EXPECT_NEAR(dubins_distance({0, 0, 0}, {10, 0, 0}, 5.0), 10.0, 1e-9);
  // Half turn to the left: a semicircle of radius 5.
  EXPECT_NEAR(dubins_distance({0, 0, 0}, {0, 10, kPi}, 5.0), kPi * 5.0, 1e-9);
  // Quarter turn.
  EXPECT_NEAR(dubins_distance({0, 0, 0}, {5, 5, kPi / 2}, 5.0), kPi * 2.5, 1e-9);
}

// The rotation-based distance (two atan2 far from the goal) against the six words' closed forms:
// random pairs near and far, headings on the grid the search uses (5 deg bins turned by exact
// primitives) and aligned pairs, where an arc of about 0 or 2 pi decides.
TEST(Dubins, FastDistanceMatchesTheClosedForms) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-60, 60), near(-12, 12), th(-kPi, kPi);
  std::uniform_int_distribution<int> bin(-36, 36);
  auto check = [](const Pose2D& a, const Pose2D& b, double r) {
    const double ref = dubins_distance_reference(a, b, r);
    ASSERT_NEAR(dubins_distance(a, b, r), ref, 1e-9 * (1.0 + ref))
        << a.x << " " << a.y << " " << a.yaw << " -> " << b.x << " " << b.y << " " << b.yaw;
    ASSERT_NEAR(dubins_distance(a, std::cos(a.yaw), std::sin(a.yaw), b, std::cos(b.yaw),
                                std::sin(b.yaw), r),
                ref, 1e-9 * (1.0 + ref));
  };
  for (int k = 0; k < 100000; ++k) {
    const Pose2D a{u(rng), u(rng), th(rng)};
    check(a, {u(rng), u(rng), th(rng)}, 5.26);
    check(a, {a.x + near(rng), a.y + near(rng), th(rng)}, 5.26);
    check(a, {a.x + near(rng), a.y + near(rng), bin(rng) * kPi / 36}, 5.26);
  }
  for (int k = 0; k < 2000; ++k) {
    const double yaw = bin(rng) * kPi / 36, dist = 0.5 + std::abs(u(rng));
    const Pose2D a{u(rng), u(rng), yaw};
    const Pose2D ahead{a.x + dist * std::cos(yaw), a.y + dist * std::sin(yaw), yaw};
    check(a, ahead, 5.0);  // straight ahead: LSL and RSR with arcs of 0
    check(ahead, a, 5.0);  // straight behind
    check(a, {a.x, a.y, yaw}, 5.0);
    check(a, {a.x, a.y, normalize_angle(yaw + kPi)}, 5.0);
  }
  EXPECT_NEAR(dubins_distance({0, 0, 0}, {10, 0, 0}, 5.0), 10.0, 1e-12);
  EXPECT_EQ(dubins_distance({std::nan(""), 0, 0}, 1.0, 0.0, {10, 0, 0}, 1.0, 0.0, 5.0), 0.0);
  EXPECT_EQ(dubins_distance({0, 0, 0}, 1.0, 0.0, {10, 5, 1.0}, std::cos(1.0), std::sin(1.0), -1.0),
            0.0);
}

TEST(Dubins, RejectsNonFinite) {
  EXPECT_FALSE(dubins_shortest({std::nan(""), 0, 0}, {1, 1, 0}, 5.0).valid);
  EXPECT_FALSE(dubins_shortest({0, 0, 0}, {1, 1, 0}, -1.0).valid);
}

// The angle wraps avoid std::fmod for the usual range; they must still agree with it bit for bit
// (sign of zero included), so that the search's results do not depend on the shortcut.
TEST(Angles, WrapsMatchTheLibraryRemainderBitForBit) {
  auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  auto ref_mod2pi = [](double a) {
    a = std::fmod(a, kTwoPi);
    return a < 0.0 ? a + kTwoPi : a;
  };
  auto ref_normalize = [](double a) {
    a = std::fmod(a + kPi, kTwoPi);
    if (a <= 0.0) a += kTwoPi;
    return a - kPi;
  };
  std::vector<double> xs = {0.0,
                            -0.0,
                            kPi,
                            -kPi,
                            kTwoPi,
                            -kTwoPi,
                            2 * kTwoPi,
                            -2 * kTwoPi,
                            std::nextafter(kTwoPi, 0.0),
                            std::nextafter(-kTwoPi, 0.0),
                            std::nextafter(2 * kTwoPi, 0.0),
                            1e-300,
                            -1e-300,
                            1e6,
                            -1e6};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  for (int k = 0; k < 200000; ++k) xs.push_back(u(rng));
  for (double x : xs) {
    ASSERT_TRUE(same_bits(fmod_two_pi(x), std::fmod(x, kTwoPi))) << x;
    ASSERT_TRUE(same_bits(mod2pi(x), ref_mod2pi(x))) << x;
    ASSERT_TRUE(same_bits(normalize_angle(x), ref_normalize(x))) << x;
  }
  EXPECT_TRUE(std::isnan(mod2pi(std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(std::isnan(normalize_angle(std::nan(""))));
}

}  // namespace
}  // namespace ffrs
