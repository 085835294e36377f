// Clearance: the bench README's clearance metric (path_clearance), the search's clearance
// estimate and cost (clearance_cost.hpp), and the planner keeping its distance where there is
// room while still passing where there is none.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "ffrs_core/clearance_cost.hpp"
#include "ffrs_core/hybrid_astar.hpp"
#include "ffrs_core/obstacle_heuristic.hpp"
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

TEST(ClearanceCost, TheTightBandChargesOnlyBelowItsClearance) {
  // d 1.5 m, w 1; t 0.6 m, w_t 10: above t the desired band alone, below it both.
  EXPECT_DOUBLE_EQ(clearance_penalty(2.0, 1.5, 1.0, 0.6, 10.0), 0.0);
  EXPECT_DOUBLE_EQ(clearance_penalty(1.0, 1.5, 1.0, 0.6, 10.0), 1.0 * (0.5 / 1.5) * (0.5 / 1.5));
  EXPECT_DOUBLE_EQ(clearance_penalty(0.6, 1.5, 1.0, 0.6, 10.0), 1.0 * (0.9 / 1.5) * (0.9 / 1.5));
  EXPECT_DOUBLE_EQ(clearance_penalty(0.3, 1.5, 1.0, 0.6, 10.0), 0.64 + 10.0 * 0.25);
  EXPECT_DOUBLE_EQ(clearance_penalty(-1.0, 1.5, 1.0, 0.6, 10.0), 1.0 + 10.0);  // clamped at 0
  EXPECT_DOUBLE_EQ(clearance_penalty(0.3, 1.5, 1.0), 0.64);                    // no band
  EXPECT_DOUBLE_EQ(clearance_penalty(0.3, 0.0, 1.0, 0.6, 10.0), 0.0);          // cost off
  // The class charges the same, and a tight band alone turns the cost on.
  auto ctx = test::make_context(walled());
  const ClearanceCost cc(ctx, Footprint{}, 1.5, 1.0, 0.6, 10.0);
  const double c = cc.clearance(40.3, 12.3, 1, 0);
  EXPECT_NEAR(cc.penalty(40.3, 12.3, 1, 0), clearance_penalty(c, 1.5, 1.0, 0.6, 10.0), 1e-12);
  EXPECT_TRUE(ClearanceCost(ctx, Footprint{}, 1.5, 0.0, 0.6, 10.0).enabled());
  EXPECT_FALSE(ClearanceCost(ctx, Footprint{}, 1.5, 0.0, 0.6, 0.0).enabled());
}

TEST(SearchClearance, TheTightBandLiftsAGrazeThatTheDesiredBandLeaves) {
  // 0.5 m cells: a wall (y <= 11) with a 4.5 m long step 0.5 m high at x 48..52.5; start and
  // goal 0.8 m above the wall, 80 m apart. The plain path passes the step at 0.3 m; a tight
  // band alone (no desired-band weight) lifts it past the step, for less length than the
  // default desired band takes to keep its distance.
  auto ctx =
      test::make_context(test::make_grid(200, 80, 0.5, {{0, 199, 20, 21}, {96, 104, 22, 22}}));
  const Pose2D s{10, 12.8, 0}, g{90, 12.8, 0};
  PlannerParams off, tight, defaults;
  off.search.clearance = 0.0;
  off.repair_margin = 0.0;  // the graze repair (tested below) would lift the plain path too
  tight.search.clearance_weight = 0.0;
  tight.search.clearance_tight = 0.6;
  tight.search.clearance_tight_weight = 10.0;
  auto run = [&](const PlannerParams& p) {
    const PlanResult r = Planner(ctx, p).plan(s, g);
    EXPECT_EQ(r.status, PlanStatus::kOk) << r.reason;
    return evaluate_path(ctx->grid, Footprint{}, 0.2, r.path, s, g);
  };
  const PathEvaluation e_off = run(off), e_tight = run(tight), e_def = run(defaults);
  EXPECT_FALSE(e_tight.erroneous);
  EXPECT_LT(e_off.clearance, 0.5);
  EXPECT_GE(e_tight.clearance, 0.5);
  EXPECT_GE(e_def.clearance, 0.5);
  EXPECT_LT(e_tight.length_ratio, e_def.length_ratio);
  // A band above the desired clearance is named.
  PlannerParams bad = tight;
  bad.search.clearance_tight = 2.0;  // clearance + clearance_soft = 1.5 m
  EXPECT_NE(Planner(ctx, bad).plan(s, g).reason.find("clearance_tight"), std::string::npos);
  bad = tight;
  bad.search.clearance_tight_weight = -1.0;
  EXPECT_NE(Planner(ctx, bad).plan(s, g).reason.find("clearance_tight_weight"), std::string::npos);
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
  PlannerParams heavy = on;
  heavy.search.clearance_weight = 3.0;
  const PathEvaluation e_on = run(on), e_off = run(off), e_heavy = run(heavy);
  EXPECT_FALSE(e_on.erroneous);
  EXPECT_LT(e_off.clearance, 1.0);  // 0.75 m: past the block's corner
  // The default weight keeps the path off the block (0.5 m and more); a heavier one keeps the
  // desired 1 m.
  EXPECT_GE(e_on.clearance, 0.5);
  EXPECT_GE(e_heavy.clearance, 1.0);
  EXPECT_LT(e_on.length_ratio, 1.15);
  EXPECT_LT(e_heavy.length_ratio, 1.15);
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

TEST(SearchClearance, ASearchWithoutTheCostIsTheSearchWithTheCostOff) {
  // One search object, its cost switched off for one search, against a search built without
  // the cost; the next search with the cost is unchanged by the switch.
  auto ctx = test::make_context(road_with_block(0));
  auto checker = std::make_shared<CollisionChecker>(ctx, Footprint{}, 0.15);
  SearchParams on, off;
  off.clearance = 0.0;
  auto h_on = std::make_shared<ObstacleHeuristic>(ctx, 0.8);
  h_on->set_clearance_cost(on.clearance + on.clearance_soft, on.clearance_weight, 1.0,
                           on.clearance_end_zone);
  HybridAStar with_cost(ctx, checker, on, 0.19, 0.1, h_on);
  HybridAStar again(ctx, checker, on, 0.19, 0.1, h_on);
  HybridAStar without(ctx, checker, off, 0.19, 0.1, std::make_shared<ObstacleHeuristic>(ctx, 0.8));
  const Pose2D s{20, 12.5, 0}, g{100, 12.5, 0};
  const auto far = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  const SearchResult plain = with_cost.search(s, g, far, {}, /*clearance_cost=*/false);
  const SearchResult ref = without.search(s, g, far);
  const SearchResult charged = with_cost.search(s, g, far);
  const SearchResult fresh = again.search(s, g, far);
  for (const SearchResult* r : {&plain, &ref, &charged, &fresh})
    ASSERT_EQ(r->status, SearchStatus::kOk) << r->reason;
  auto same = [](const SearchResult& a, const SearchResult& b) {
    if (a.segments.size() != b.segments.size()) return false;
    for (std::size_t k = 0; k < a.segments.size(); ++k)
      if (std::abs(a.segments[k].length - b.segments[k].length) > 1e-12 ||
          std::abs(a.segments[k].kappa - b.segments[k].kappa) > 1e-12)
        return false;
    return true;
  };
  EXPECT_TRUE(same(plain, ref));
  EXPECT_TRUE(same(charged, fresh));
  EXPECT_FALSE(same(plain, charged));
  // Under the cost, the plain path (past the block's corner) costs more than its length and
  // more than the path of the search with the cost, which is longer.
  const Point2 a{s.x, s.y}, b{g.x, g.y};
  const double c_plain = with_cost.chain_cost(s, plain.segments, a, b);
  const double c_charged = with_cost.chain_cost(s, charged.segments, a, b);
  EXPECT_GT(c_plain, total_length(plain.segments) + 0.5);
  EXPECT_LT(c_charged, c_plain);
  EXPECT_GT(total_length(charged.segments), total_length(plain.segments));
  // Without the cost, the cost of a chain is its length.
  EXPECT_DOUBLE_EQ(without.chain_cost(s, plain.segments, a, b), total_length(plain.segments));
}

TEST(SearchClearance, TheComparisonKeepsThePathThatCostsLess) {
  // Where the search with the cost found the cheaper path (around the block at a distance),
  // the comparison with the plain search keeps it: the same path as without the comparison.
  auto ctx = test::make_context(road_with_block(0));
  const Pose2D s{20, 12.5, 0}, g{100, 12.5, 0};
  PlannerParams compare, single;
  compare.clearance_compare = true;
  compare.clearance_compare_time = 10.0;  // no deadline from the first search's time
  compare.clearance_compare_max = 30.0;
  Planner pc(ctx, compare), ps(ctx, single);
  const PlanResult rc = pc.plan(s, g), rs = ps.plan(s, g);
  ASSERT_EQ(rc.status, PlanStatus::kOk) << rc.reason;
  ASSERT_EQ(rs.status, PlanStatus::kOk) << rs.reason;
  EXPECT_FALSE(rc.plain_search);
  ASSERT_EQ(rc.path.size(), rs.path.size());
  for (std::size_t k = 0; k < rc.path.size(); ++k) {
    EXPECT_DOUBLE_EQ(rc.path[k].x, rs.path[k].x);
    EXPECT_DOUBLE_EQ(rc.path[k].y, rs.path[k].y);
  }
  EXPECT_GT(rc.expansions, rs.expansions);  // the plain search ran
  // A first search that expanded fewer states per metre of its cost than the density is not
  // compared: the same expansions as the single search.
  PlannerParams dense = compare;
  dense.clearance_compare_density = 1e6;
  const PlanResult rd = Planner(ctx, dense).plan(s, g);
  ASSERT_EQ(rd.status, PlanStatus::kOk) << rd.reason;
  EXPECT_EQ(rd.expansions, rs.expansions);
  EXPECT_FALSE(rd.plain_search);
  dense.clearance_compare_density = 0.5 * static_cast<double>(rs.expansions) / 100.0;
  // The path costs less than 200 m, so half its expansions per 100 m is a density it exceeds.
  EXPECT_GT(Planner(ctx, dense).plan(s, g).expansions, rs.expansions);
  // A bad setting is named.
  PlannerParams bad = compare;
  bad.clearance_compare_time = -1.0;
  EXPECT_NE(Planner(ctx, bad).plan(s, g).reason.find("clearance_compare_time"), std::string::npos);
  bad = compare;
  bad.clearance_compare_density = -1.0;
  EXPECT_NE(Planner(ctx, bad).plan(s, g).reason.find("clearance_compare_density"),
            std::string::npos);
}

TEST(GrazeRepair, LiftsAGrazeOfTheSearchPathAndLeavesTheRestOfThePath) {
  // The map of the tight-band test: the path of the search without the cost passes the step at
  // 0.3 m. The repair searches the stretch around it again with a 0.55 m margin; the path then
  // keeps 0.5 m, a little longer, and agrees with the unrepaired one away from the step.
  auto ctx =
      test::make_context(test::make_grid(200, 80, 0.5, {{0, 199, 20, 21}, {96, 104, 22, 22}}));
  const Pose2D s{10, 12.8, 0}, g{90, 12.8, 0};
  PlannerParams plain, repaired;
  plain.search.clearance = 0.0;
  plain.repair_margin = 0.0;
  repaired.search.clearance = 0.0;
  const PlanResult r0 = Planner(ctx, plain).plan(s, g);
  const PlanResult r1 = Planner(ctx, repaired).plan(s, g);
  ASSERT_EQ(r0.status, PlanStatus::kOk) << r0.reason;
  ASSERT_EQ(r1.status, PlanStatus::kOk) << r1.reason;
  const PathEvaluation e0 = evaluate_path(ctx->grid, Footprint{}, 0.2, r0.path, s, g);
  const PathEvaluation e1 = evaluate_path(ctx->grid, Footprint{}, 0.2, r1.path, s, g);
  EXPECT_EQ(r0.repairs, 0);
  EXPECT_EQ(r1.repairs, 1);
  EXPECT_LT(e0.clearance, 0.5);
  EXPECT_GE(e1.clearance, 0.5);
  EXPECT_FALSE(e1.erroneous);
  EXPECT_GT(r1.length, r0.length);
  EXPECT_LT(r1.length, r0.length + 3.0);
  // Far from the step (x < 30: more than a window before it) the raw paths coincide: every
  // point of the repaired one lies on the unrepaired polyline.
  auto off_polyline = [&](const Pose2D& p) {
    double best = 1e9;
    for (std::size_t k = 0; k + 1 < r0.raw_path.size(); ++k) {
      const Pose2D& a = r0.raw_path[k];
      const Pose2D& b = r0.raw_path[k + 1];
      const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
      const double t =
          l2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy));
    }
    return best;
  };
  int compared = 0;
  for (const Pose2D& p : r1.raw_path) {
    if (p.x > 30.0) break;
    EXPECT_LT(off_polyline(p), 0.01) << p.x << ", " << p.y;
    ++compared;
  }
  EXPECT_GT(compared, 20);
}

TEST(GrazeRepair, KeepsThePathWhereOnlyATightPassageLeads) {
  // Through the 2.5 m gap (0.25 m each side) no 0.55 m margin passes: the path comes unrepaired.
  auto tight = test::make_context(road_with_block(19));
  const Pose2D s{20, 17.25, 0}, g{100, 17.25, 0};
  const PlanResult r = Planner(tight, PlannerParams{}).plan(s, g);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_EQ(r.repairs, 0);
  EXPECT_LT(evaluate_path(tight->grid, Footprint{}, 0.2, r.path, s, g).clearance, 0.5);
  // Bad settings are named.
  for (auto set : {+[](PlannerParams* p) { p->repair_margin = -1.0; },
                   +[](PlannerParams* p) { p->repair_window = 0.0; },
                   +[](PlannerParams* p) { p->repair_end_zone = std::nan(""); },
                   +[](PlannerParams* p) { p->repair_extra = -0.1; },
                   +[](PlannerParams* p) { p->repair_time = 1e9; },
                   +[](PlannerParams* p) { p->repair_time_max = -1.0; }}) {
    PlannerParams bad;
    set(&bad);
    EXPECT_NE(Planner(tight, bad).plan(s, g).reason.find("repair_"), std::string::npos);
  }
}

TEST(GrazeRepair, TheSearchsCostLimitDropsWhatCannotComeWithinIt) {
  // The repair's search bound: with a limit above the path's cost the same path comes; with one
  // below the obstacle-free distance nothing does, and fewer states are expanded.
  auto ctx = test::make_context(road_with_block(0));
  auto checker = std::make_shared<CollisionChecker>(ctx, Footprint{}, 0.15);
  SearchParams sp;
  HybridAStar search(ctx, checker, sp, 0.19, 0.1, std::make_shared<ObstacleHeuristic>(ctx, 0.8));
  const Pose2D s{20, 12.5, 0}, g{100, 12.5, 0};
  const auto far = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  const SearchResult free = search.search(s, g, far, {}, false);
  ASSERT_EQ(free.status, SearchStatus::kOk) << free.reason;
  const SearchResult loose = search.search(s, g, far, {}, false, free.length * 1.2);
  ASSERT_EQ(loose.status, SearchStatus::kOk) << loose.reason;
  EXPECT_DOUBLE_EQ(loose.length, free.length);
  const SearchResult tight = search.search(s, g, far, {}, false, 75.0);  // < 80 m apart
  EXPECT_EQ(tight.status, SearchStatus::kNoPath);
  EXPECT_LT(tight.expansions, free.expansions);
  // The limit holds for one search only.
  EXPECT_EQ(search.search(s, g, far, {}, false).status, SearchStatus::kOk);
}

}  // namespace
}  // namespace ffrs
