// Clearance: the bench README's clearance metric (path_clearance), the search's clearance
// estimate and cost (clearance_cost.hpp), and the planner keeping its distance where there is
// room while still passing where there is none.
#include <gtest/gtest.h>

#include <cmath>

#include "ffrs_core/clearance_cost.hpp"
#include "ffrs_core/path_metrics.hpp"
#include "ffrs_core/planner.hpp"
#include "test_util.hpp"

namespace ffrs {
namespace {

// A straight path heading +x at height y from x0 to x1, points every 0.5 m.
Path straight(double x0, double x1, double y) {
  Path p;
  for (double x = x0; x <= x1 + 1e-9; x += 0.5) p.push_back({x, y, 0.0});
  return p;
}

// A wall of cells j = 10 (y in [10, 11]) under x in [0, 100).
GridMap walled() { return test::make_grid(100, 40, 1.0, {{0, 99, 10, 10}}); }

TEST(PathClearance, IsTheLargestFreeRungOfTheLadder) {
  const GridMap g = walled();
  const Footprint f;  // 3 x 2 m: its lower side is 1 m below the rear-axle line
  // Gap between the footprint's side and the wall's top edge (y = 11): y - 1 - 11.
  EXPECT_DOUBLE_EQ(path_clearance(g, f, straight(10, 60, 12.1)), 0.0);   // 0.1 m
  EXPECT_DOUBLE_EQ(path_clearance(g, f, straight(10, 60, 12.3)), 0.25);  // 0.3 m
  EXPECT_DOUBLE_EQ(path_clearance(g, f, straight(10, 60, 12.8)), 0.75);  // 0.8 m
  EXPECT_DOUBLE_EQ(path_clearance(g, f, straight(10, 60, 13.6)), 1.5);   // 1.6 m
  EXPECT_DOUBLE_EQ(path_clearance(g, f, straight(10, 60, 20.0)), 2.0);   // every rung
  // The map's border counts: 1.6 m from the top edge (y = 40) on the upper side.
  EXPECT_DOUBLE_EQ(path_clearance(g, f, straight(10, 60, 37.4)), 1.5);
}

TEST(PathClearance, LeavesOutFiveMetresAtEachEnd) {
  // Blocks beside the first and the last 2 m only: beyond the reach of the largest rung's
  // footprint from the measured stretch (x in [15, 55]).
  const GridMap g = test::make_grid(100, 40, 1.0, {{10, 11, 17, 17}, {60, 61, 17, 17}});
  const Footprint f;
  EXPECT_DOUBLE_EQ(path_clearance(g, f, straight(10, 60, 15.5)), 2.0);
  // A block in the middle of the path: 0.6 m from the footprint's upper side.
  const GridMap h = test::make_grid(100, 40, 1.0, {{30, 33, 17, 17}});
  double at = 0.0;
  EXPECT_DOUBLE_EQ(path_clearance(h, f, straight(10, 60, 15.4), &at), 0.5);
  EXPECT_GT(at, 15.0);  // where the 0.75 m rung first collides: beside the block
  EXPECT_LT(at, 24.0);
  // A path of at most 10 m has nothing left to measure.
  EXPECT_DOUBLE_EQ(path_clearance(h, f, straight(28, 37, 15.4)), 2.0);
}

TEST(PathClearance, IsReportedByEvaluatePathAndTheRunSummary) {
  const GridMap g = walled();
  RunAccumulator acc(0.2, 1.0);
  for (double y : {12.3, 12.8, 13.6}) {
    const Path p = straight(10, 60, y);
    const PathEvaluation e = evaluate_path(g, Footprint{}, 0.2, p, p.front(), p.back());
    acc.add(&e, 1.0);
  }
  const RunSummary s = acc.summary();
  EXPECT_EQ(s.clearance_m.n, 3u);
  EXPECT_DOUBLE_EQ(s.clearance_m.p50, 0.75);
  EXPECT_EQ(s.clearance_under_half, 1u);    // 0.25
  EXPECT_EQ(s.clearance_under_target, 2u);  // 0.25, 0.75 < 1.0
  EXPECT_NE(format_table1(s, "t").find("paths with clearance < 0.5 m"), std::string::npos);
}

TEST(ClearanceCost, EstimatesTheFootprintsDistanceAndChargesOnlyBelowTheDesired) {
  auto ctx = test::make_context(walled());
  const ClearanceCost cc(ctx, Footprint{}, 1.0, 8.0);
  for (double gap : {0.2, 0.5, 0.9, 1.4, 3.0}) {
    const double y = 12.0 + gap;  // side 1 m below the rear axle, wall top at y = 11
    for (double yaw : {0.0, kPi}) {
      const double c = cc.clearance(40.3, y, std::cos(yaw), std::sin(yaw));
      EXPECT_NEAR(c, gap, 0.05) << "gap " << gap << " yaw " << yaw;
    }
  }
  EXPECT_DOUBLE_EQ(cc.penalty(40.3, 15.0, 1, 0), 0.0);  // 3 m: nothing to pay
  EXPECT_NEAR(cc.penalty(40.3, 12.5, 1, 0), 8.0 * 0.25, 0.3);
  EXPECT_GT(cc.penalty(40.3, 12.2, 1, 0), cc.penalty(40.3, 12.5, 1, 0));
  EXPECT_FALSE(ClearanceCost(ctx, Footprint{}, 0.0, 8.0).enabled());
}

// A 20 m wide road with a block sticking 6 m into it from below: the shortest forward path
// passes the block's corner closer than 1 m; with the clearance cost the path keeps 1 m, and
// through a gap only 2.5 m wide (0.25 m each side) a path still comes.
GridMap road_with_block(int gap_top) {
  std::vector<std::array<int, 4>> b = {{0, 119, 0, 9}, {0, 119, 30, 39}, {55, 60, 10, 15}};
  if (gap_top > 0) b.push_back({55, 60, gap_top, 29});
  return test::make_grid(120, 40, 1.0, b);
}

TEST(SearchClearance, KeepsItsDistanceWhereThereIsRoomAndPassesWhereThereIsNone) {
  auto ctx = test::make_context(road_with_block(0));
  const Pose2D s{20, 12.5, 0}, g{100, 12.5, 0};
  PlannerParams on, off;
  off.search.clearance = 0.0;
  auto run = [&](const PlannerParams& p) {
    Planner pl(ctx, p);
    const PlanResult r = pl.plan(s, g);
    EXPECT_EQ(r.status, PlanStatus::kOk) << r.reason;
    return evaluate_path(ctx->grid, Footprint{}, 0.2, r.path, s, g);
  };
  const PathEvaluation e_on = run(on), e_off = run(off);
  EXPECT_FALSE(e_on.erroneous);
  EXPECT_LT(e_off.clearance, 1.0);  // 0.75 m: past the block's corner
  EXPECT_GE(e_on.clearance, 1.0);
  EXPECT_LT(e_on.length_ratio, 1.15);
  // Soft: the only way is a 2.5 m gap between the block (y <= 16) and a second one (y >= 18.5).
  auto tight = test::make_context(road_with_block(19));
  const Pose2D s2{20, 17.25, 0}, g2{100, 17.25, 0};
  Planner pl(tight, on);
  const PlanResult r = pl.plan(s2, g2);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  const PathEvaluation e = evaluate_path(tight->grid, Footprint{}, 0.2, r.path, s2, g2);
  EXPECT_FALSE(e.erroneous);
  EXPECT_LT(e.clearance, 0.5);
}

}  // namespace
}  // namespace ffrs
