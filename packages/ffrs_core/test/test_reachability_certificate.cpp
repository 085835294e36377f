#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>

#include "ffrs_core/dubins.hpp"
#include "ffrs_core/planner.hpp"
#include "ffrs_core/reachability_certificate.hpp"
#include "test_util.hpp"

namespace ffrs {
namespace {

bool contains(const std::vector<CertificateCell>& v, const CertificateCell& c) {
  return std::find(v.begin(), v.end(), c) != v.end();
}

/// A random forward path of length `len` with |curvature| <= kappa: 1-4 constant-curvature
/// pieces, half of the time at the extremes (the envelopes' own profiles).
Pose2D random_path_end(std::mt19937& rng, const Pose2D& from, double len, double kappa) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int pieces = 1 + static_cast<int>(u(rng) * 4);
  std::vector<double> cuts{0.0, len};
  for (int i = 1; i < pieces; ++i) cuts.push_back(u(rng) * len);
  std::sort(cuts.begin(), cuts.end());
  Pose2D p = from;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double k = u(rng) < 0.5 ? (u(rng) < 0.5 ? -kappa : kappa) : kappa * (2 * u(rng) - 1);
    p = propagate(p, k, cuts[i + 1] - cuts[i]);
  }
  return p;
}

RobotModel robot() { return RobotModel{}; }

/// Coarse cells: the floods of these tests stay small. Erosion 0.12 m.
CertificateParams coarse() {
  CertificateParams cp;
  cp.cell = 0.1;
  cp.heading_bins = 120;
  cp.step = 2.0;
  cp.time_budget_s = 1e6;  // deterministic: the floods are bounded by max_cells only
  return cp;
}

TEST(ReachabilityCertificate, StepNeighboursHoldTheEndOfEveryPathOfOneStep) {
  auto ctx = test::make_context(test::make_grid(40, 40, 1.0));
  for (double step : {0.5, 1.0, 2.0, 3.0}) {
    CertificateParams cp;
    cp.step = step;
    if (step >= 2.0) {  // also the thin heading-aligned cells of ffrs_certify's second tier
      cp.cell = 0.1;
      cp.cell_across = 0.02;
      cp.heading_bins = 720;
    }
    ReachabilityCertifier cert(ctx, robot(), cp);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> pos(15.0, 25.0), yaw(-kPi, kPi);
    std::vector<CertificateCell> fwd, bwd;
    for (int trial = 0; trial < 3000; ++trial) {
      const Pose2D a{pos(rng), pos(rng), yaw(rng)};
      const Pose2D b = random_path_end(rng, a, step, 0.2);
      fwd.clear();
      bwd.clear();
      cert.step_neighbours(cert.cell_of(a), +1, &fwd);
      cert.step_neighbours(cert.cell_of(b), -1, &bwd);
      ASSERT_TRUE(contains(fwd, cert.cell_of(b))) << "step " << step << " trial " << trial;
      ASSERT_TRUE(contains(bwd, cert.cell_of(a))) << "step " << step << " trial " << trial;
    }
  }
}

TEST(ReachabilityCertificate, NeighboursHoldTheEndOfEveryShorterPath) {
  auto ctx = test::make_context(test::make_grid(40, 40, 1.0));
  CertificateParams cp;
  cp.step = 1.5;
  ReachabilityCertifier cert(ctx, robot(), cp);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(15.0, 25.0), yaw(-kPi, kPi), len(0.0, 1.5);
  std::vector<CertificateCell> fwd, bwd;
  for (int trial = 0; trial < 3000; ++trial) {
    const Pose2D a{pos(rng), pos(rng), yaw(rng)};
    const Pose2D b = random_path_end(rng, a, len(rng), 0.2);
    fwd.clear();
    bwd.clear();
    cert.neighbours(cert.cell_of(a), +1, 0.0, 1.5, &fwd);
    cert.neighbours(cert.cell_of(b), -1, 0.0, 1.5, &bwd);
    if (cert.cell_of(a) == cert.cell_of(b)) continue;
    ASSERT_TRUE(contains(fwd, cert.cell_of(b))) << trial;
    ASSERT_TRUE(contains(bwd, cert.cell_of(a))) << trial;
  }
}

TEST(ReachabilityCertificate, NoFreePoseLiesInACellCalledBlocked) {
  // Clutter of 1 m blocks; every pose the exact checker calls free must be possibly free.
  std::vector<std::array<int, 4>> blocks;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> cell(0, 39);
  for (int b = 0; b < 60; ++b) {
    const int i = cell(rng), j = cell(rng);
    blocks.push_back({i, i, j, j});
  }
  auto ctx = test::make_context(test::make_grid(40, 40, 1.0, blocks));
  CertificateParams thin;
  thin.cell = 0.1;
  thin.cell_across = 0.02;
  thin.heading_bins = 720;
  ReachabilityCertifier square(ctx, robot(), CertificateParams{}), aligned(ctx, robot(), thin);
  CollisionChecker exact(ctx, robot().footprint, 0.0);
  std::uniform_real_distribution<double> pos(0.0, 40.0), yaw(-kPi, kPi);
  int free = 0, rejected = 0;
  for (int trial = 0; trial < 40000; ++trial) {
    const ReachabilityCertifier& cert = trial % 2 ? square : aligned;
    const Pose2D q{pos(rng), pos(rng), yaw(rng)};
    const bool ok = exact.pose_free(q);
    const bool maybe = cert.possibly_free(cert.cell_of(q));
    if (ok) {
      ++free;
      ASSERT_TRUE(maybe) << q.x << " " << q.y << " " << q.yaw;
    } else if (!maybe) {
      ++rejected;
    }
  }
  EXPECT_GT(free, 1000);
  EXPECT_GT(rejected, 1000);  // the test is not vacuous: it does reject cells
}

// A 4 m wide, 12 m deep dead end open to the west, in a 34 m x 20 m yard.
GridMap dead_end_yard() {
  return test::make_grid(34, 20, 1.0, {{18, 31, 6, 7}, {18, 31, 12, 13}, {30, 31, 6, 13}});
}

TEST(ReachabilityCertificate, ProvesAGoalFacingOutOfADeadEndUnreachable) {
  auto ctx = test::make_context(dead_end_yard());
  const Pose2D start{5, 10, 0}, goal{26, 10, kPi};  // leaving the dead end: needs a U-turn in 4 m
  const PlanResult r = Planner(ctx, PlannerParams{}).plan(start, goal);
  ASSERT_NE(r.status, PlanStatus::kOk);
  ReachabilityCertifier cert(ctx, robot(), coarse());
  const CertificateResult c = cert.certify(start, goal);
  EXPECT_EQ(c.verdict, CertificateVerdict::kUnreachable) << c.reason;
  EXPECT_NE(c.reason.find("goal"), std::string::npos) << c.reason;
}

TEST(ReachabilityCertificate, ProvesAStartFacingIntoADeadEndBoxedIn) {
  auto ctx = test::make_context(dead_end_yard());
  const Pose2D start{24, 10, 0}, goal{5, 10, kPi};
  ReachabilityCertifier cert(ctx, robot(), coarse());
  const CertificateResult c = cert.certify(start, goal);
  EXPECT_EQ(c.verdict, CertificateVerdict::kUnreachable) << c.reason;
  EXPECT_NE(c.reason.find("start"), std::string::npos) << c.reason;
  // Entering the dead end is possible: the reverse query is not provable.
  EXPECT_EQ(cert.certify({5, 10, 0}, {24, 10, 0}).verdict, CertificateVerdict::kNotProven);
}

TEST(ReachabilityCertificate, ProvesOnlyTheGapTheRobotCannotPass) {
  // A wall across a 0.1 m map with a gap of 2.1 m (the robot is 2.0 m wide and fits, as the
  // planner's final retry shows on the same gap in test_planner.cpp) or of 1.7 m (impassable,
  // and narrower than the eroded footprint).
  for (int gap : {21, 17}) {
    const int lo = 60 - gap / 2, hi = lo + gap;
    auto ctx = test::make_context(
        test::make_grid(240, 120, 0.1, {{120, 129, 0, lo - 1}, {120, 129, hi, 119}}));
    ReachabilityCertifier cert(ctx, robot(), coarse());
    const CertificateResult c = cert.certify({4, 6.0, 0}, {20, 6.0, 0});
    EXPECT_EQ(c.verdict,
              gap == 21 ? CertificateVerdict::kNotProven : CertificateVerdict::kUnreachable)
        << gap << ": " << c.reason;
  }
}

/// A pose within `tol` of `p`: position uniform in the disk, heading uniform in the range.
Pose2D perturbed(std::mt19937& rng, const Pose2D& p, const EndTolerance& tol) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = tol.position * std::sqrt(u(rng)), phi = kTwoPi * u(rng);
  return {p.x + r * std::cos(phi), p.y + r * std::sin(phi), p.yaw + tol.heading * (2 * u(rng) - 1)};
}

TEST(ReachabilityCertificate, EndCellsAndFansHoldEveryPoseWithinTheTolerance) {
  auto ctx = test::make_context(test::make_grid(40, 40, 1.0));
  const auto less = [](const CertificateCell& a, const CertificateCell& b) {
    return std::tie(a.k, a.iu, a.iv) < std::tie(b.k, b.iu, b.iv);
  };
  CertificateParams thin = coarse();
  thin.cell_across = 0.04;
  thin.heading_bins = 360;
  thin.step = 3.0;
  const EndTolerance tol{0.5, 5.0 * kPi / 180.0};
  int checked = 0;
  for (const CertificateParams& cp : {coarse(), thin}) {
    ReachabilityCertifier cert(ctx, robot(), cp);
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> pos(15.0, 25.0), yaw(-kPi, kPi), len(0.0, cp.step);
    for (int anchor = 0; anchor < 8; ++anchor) {
      const Pose2D p{pos(rng), pos(rng), yaw(rng)};
      std::vector<CertificateCell> cells = cert.end_cells(p, tol), fwd = cert.end_fan(p, tol, +1),
                                   bwd = cert.end_fan(p, tol, -1);
      for (auto* v : {&cells, &fwd, &bwd}) std::sort(v->begin(), v->end(), less);
      const auto in = [&](const std::vector<CertificateCell>& v, const CertificateCell& c) {
        return std::binary_search(v.begin(), v.end(), c, less);
      };
      for (int trial = 0; trial < 300; ++trial) {
        const Pose2D q = perturbed(rng, p, tol);
        ASSERT_TRUE(in(cells, cert.cell_of(q))) << anchor << " " << trial;
        // Forward from q, and backward from q (a forward path of the reversed robot).
        const Pose2D ahead = random_path_end(rng, q, len(rng), 0.2);
        Pose2D behind = random_path_end(rng, {q.x, q.y, q.yaw + kPi}, len(rng), 0.2);
        behind.yaw -= kPi;
        ASSERT_TRUE(in(fwd, cert.cell_of(ahead))) << anchor << " " << trial;
        ASSERT_TRUE(in(bwd, cert.cell_of(behind))) << anchor << " " << trial;
        ++checked;
      }
      // Not vacuous: the region is far larger than one cell, the fans larger than the region.
      EXPECT_GT(cells.size(), 200u);
      EXPECT_GT(fwd.size(), 4 * cells.size());
    }
  }
  EXPECT_EQ(checked, 2 * 8 * 300);
}

TEST(ReachabilityCertificate, ATolerantProofStillHoldsUntilTheWrongHeadingIsAllowed) {
  auto ctx = test::make_context(dead_end_yard());
  ReachabilityCertifier cert(ctx, robot(), coarse());
  const EndTolerance slack{0.5, 5.0 * kPi / 180.0};
  // Leaving the dead end: the goal region of 0.5 m and 5 deg is just as enclosed.
  const CertificateResult out = cert.certify({5, 10, 0}, {26, 10, kPi}, slack);
  EXPECT_EQ(out.verdict, CertificateVerdict::kUnreachable) << out.reason;
  EXPECT_NE(out.reason.find("goal"), std::string::npos) << out.reason;
  // Entering it facing in and boxed in: the start region too.
  const CertificateResult in = cert.certify({24, 10, 0}, {5, 10, kPi}, slack);
  EXPECT_EQ(in.verdict, CertificateVerdict::kUnreachable) << in.reason;
  EXPECT_NE(in.reason.find("start"), std::string::npos) << in.reason;
  // Where the tolerance admits a reachable pose the proof must go. Coarser cells keep these
  // floods small; they still prove both exact goals enclosed, so the tolerance makes the change.
  CertificateParams cp = coarse();
  cp.cell = 0.2;
  cp.heading_bins = 72;
  ReachabilityCertifier coarser(ctx, robot(), cp);
  for (const Pose2D& g : {Pose2D{26, 10, kPi}, Pose2D{22, 10, kPi}})
    ASSERT_EQ(coarser.certify({5, 10, 0}, g).verdict, CertificateVerdict::kUnreachable);
  // Any goal heading: the robot drives in and stops facing east.
  EXPECT_EQ(coarser.certify({5, 10, 0}, {26, 10, kPi}, {0.5, kPi}).verdict,
            CertificateVerdict::kNotProven);
  // A goal region that reaches out of the dead end (its mouth is at x = 18).
  EXPECT_EQ(coarser.certify({5, 10, 0}, {22, 10, kPi}, {6.0, 0.0}).verdict,
            CertificateVerdict::kNotProven);
  EXPECT_EQ(cert.certify({5, 10, 0}, {26, 10, kPi}, {-0.1, 0.0}).verdict,
            CertificateVerdict::kInvalid);
}

TEST(ReachabilityCertificate, NeverProvesASolvedQueryAndBoundsItsLengthFromBelow) {
  std::vector<std::array<int, 4>> blocks;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> cell(6, 25);
  for (int b = 0; b < 4; ++b) {
    const int i = cell(rng), j = cell(rng) % 14 + 3;
    blocks.push_back({i, i + 1, j, j + 1});
  }
  auto ctx = test::make_context(test::make_grid(32, 20, 1.0, blocks));
  Planner planner(ctx, PlannerParams{});
  CertificateParams cp = coarse();
  cp.cell = 0.2;
  cp.heading_bins = 72;
  ReachabilityCertifier cert(ctx, robot(), cp);
  CollisionChecker exact(ctx, robot().footprint, 0.0);
  std::uniform_real_distribution<double> x(3.0, 29.0), y(3.0, 17.0), yaw(-kPi, kPi);
  int solved = 0;
  for (int trial = 0; trial < 200 && solved < 6; ++trial) {
    const Pose2D s{x(rng), y(rng), yaw(rng)}, g{x(rng), y(rng), yaw(rng)};
    if (!exact.pose_free(s) || !exact.pose_free(g) || std::hypot(s.x - g.x, s.y - g.y) < 6)
      continue;
    const PlanResult r = planner.plan(s, g);
    if (r.status != PlanStatus::kOk) continue;
    ++solved;
    EXPECT_NE(cert.certify(s, g).verdict, CertificateVerdict::kUnreachable) << trial;
    const double lb = cert.length_lower_bound(s, g);
    EXPECT_GE(lb, 0.0) << trial;
    EXPECT_LE(lb, r.length) << trial;
  }
  EXPECT_EQ(solved, 6);
}

TEST(ReachabilityCertificate, LowerBoundOfAForcedLoopLiesWellAboveTheStraightLine) {
  // A 10 m ring road around a 16 m x 6 m block: turning back is impossible (it needs 12 m), so
  // the path from the top road to the bottom road must go round the block's east end.
  auto ctx = test::make_context(test::make_grid(36, 26, 1.0, {{10, 25, 10, 15}}));
  const Pose2D s{14, 21, 0}, g{18, 5, kPi};  // top road eastbound to bottom road westbound
  CertificateParams cp = coarse();
  cp.cell = 0.2;
  cp.heading_bins = 72;
  ReachabilityCertifier cert(ctx, robot(), cp);
  const double dubins = dubins_distance(s, g, 5.0);
  const double lb = cert.length_lower_bound(s, g);
  const PlanResult r = Planner(ctx, PlannerParams{}).plan(s, g);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  const double straight = std::hypot(g.x - s.x, g.y - s.y);
  EXPECT_LE(lb, r.length);
  EXPECT_GT(lb, 1.3 * straight) << "lower bound " << lb << ", Dubins " << dubins;
}

TEST(ReachabilityCertificate, BadInputGivesNoProof) {
  auto ctx = test::make_context(test::make_grid(20, 20, 1.0));
  ReachabilityCertifier cert(ctx, robot(), CertificateParams{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(cert.certify({nan, 5, 0}, {15, 15, 0}).verdict, CertificateVerdict::kInvalid);
  EXPECT_LT(cert.length_lower_bound({5, 5, 0}, {15, nan, 0}), 0.0);
}

}  // namespace
}  // namespace ffrs
