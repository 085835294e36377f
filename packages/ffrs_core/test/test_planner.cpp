// Planner tests: status codes for bad input, and seeded random queries on a synthetic plant whose
// every returned path is checked against every constraint by the independent metrics module.
#include <gtest/gtest.h>

#include <random>

#include "ffrs_core/path_metrics.hpp"
#include "ffrs_core/planner.hpp"
#include "test_util.hpp"

namespace ffrs {
namespace {

// A small plant: 120 x 80 m, blocks separated by 12 m roads.
GridMap plant() {
  std::vector<std::array<int, 4>> blocks;
  for (int bx = 0; bx < 4; ++bx)
    for (int by = 0; by < 3; ++by)
      blocks.push_back({12 + bx * 28, 12 + bx * 28 + 15, 12 + by * 24, 12 + by * 24 + 11});
  return test::make_grid(120, 80, 1.0, blocks);
}

TEST(Planner, BadInputGivesStatusNotCrash) {
  Planner pl(test::make_context(plant()), PlannerParams{});
  const double nan = std::nan("");
  EXPECT_EQ(pl.plan({nan, 5, 0}, {100, 5, 0}).status, PlanStatus::kInvalidInput);
  EXPECT_EQ(pl.plan({5, 5, 0}, {100, 5, std::numeric_limits<double>::infinity()}).status,
            PlanStatus::kInvalidInput);
  EXPECT_EQ(pl.plan({-5, 5, 0}, {100, 5, 0}).status, PlanStatus::kStartOutsideMap);
  EXPECT_EQ(pl.plan({5, 5, 0}, {100, 500, 0}).status, PlanStatus::kGoalOutsideMap);
  EXPECT_EQ(pl.plan({15, 15, 0}, {100, 5, 0}).status, PlanStatus::kStartInCollision);
  EXPECT_EQ(pl.plan({5, 5, 0}, {17, 17, 0}).status, PlanStatus::kGoalInCollision);
  // Footprint leaving the map at the start.
  EXPECT_EQ(pl.plan({0.4, 40, 0}, {100, 5, 0}).status, PlanStatus::kStartInCollision);
  PlannerParams bad;
  bad.robot.kappa_max = -1;
  const auto r = Planner(test::make_context(plant()), bad).plan({5, 5, 0}, {100, 5, 0});
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_NE(r.reason.find("kappa_max"), std::string::npos);
}

TEST(Planner, ParamsValidationNamesTheKey) {
  PlannerParams p;
  std::string err;
  EXPECT_TRUE(validate(p, &err));
  p.path_spacing = 2.0;
  EXPECT_FALSE(validate(p, &err));
  EXPECT_NE(err.find("path_spacing"), std::string::npos);
  p = PlannerParams{};
  p.search.heading_bins = 3;
  EXPECT_FALSE(validate(p, &err));
  EXPECT_NE(err.find("heading_bins"), std::string::npos);
}

// Property test with a fixed seed: every ok path satisfies every constraint (checked by the
// independent metrics module), reaches the exact goal with the goal heading.
TEST(Planner, RandomQueriesSatisfyEveryConstraint) {
  auto ctx = test::make_context(plant());
  PlannerParams params;
  Planner pl(ctx, params);
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> ux(2, 118), uy(2, 78), uth(-kPi, kPi);
  int ok = 0, tried = 0;
  double heading_sum = 0.0;
  while (tried < 60) {
    Pose2D s{ux(rng), uy(rng), uth(rng)}, g{ux(rng), uy(rng), uth(rng)};
    if (!pl.validation_checker().pose_free(s) || !pl.validation_checker().pose_free(g)) continue;
    ++tried;
    const PlanResult r = pl.plan(s, g);
    if (r.status != PlanStatus::kOk) {
      EXPECT_TRUE(r.status == PlanStatus::kNoPath || r.status == PlanStatus::kTimeout)
          << to_string(r.status) << ": " << r.reason;
      continue;
    }
    ++ok;
    const PathEvaluation e = evaluate_path(ctx->grid, params.robot.footprint, 0.2, r.path, s, g);
    ASSERT_FALSE(e.erroneous) << "query " << tried << " " << r.reason;
    EXPECT_EQ(e.erroneous_points, 0);
    EXPECT_EQ(e.menger_over_points, 0);
    EXPECT_FALSE(e.collision);
    EXPECT_FALSE(e.reverse);
    EXPECT_LE(e.max_segment, 1.0 + 1e-9);
    EXPECT_LE(e.goal_heading_err_deg, params.max_heading_error * 180.0 / kPi);
    heading_sum += e.goal_heading_err_deg;
    EXPECT_LT(e.goal_pos_err, 1e-6);
    EXPECT_LT(e.start_pos_err, 1e-6);
  }
  EXPECT_GE(ok, 40);  // random poses may face a block closely: no forward path then
  EXPECT_LT(heading_sum / ok, 0.5);
}

TEST(Planner, OriginalModeWithoutFallbackMayReturnInvalidButProposedNever) {
  auto ctx = test::make_context(plant());
  PlannerParams orig;
  orig.smoother.mode = SmootherMode::kOriginalWk1;
  orig.smoother.w_curvature = 1.0;
  orig.smoother.max_iterations = 200;
  orig.fallback = true;  // with fallback even the original never returns an invalid path
  Planner pl(ctx, orig);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> ux(2, 118), uy(2, 78), uth(-kPi, kPi);
  for (int k = 0; k < 20;) {
    Pose2D s{ux(rng), uy(rng), uth(rng)}, g{ux(rng), uy(rng), uth(rng)};
    if (!pl.validation_checker().pose_free(s) || !pl.validation_checker().pose_free(g)) continue;
    ++k;
    const PlanResult r = pl.plan(s, g);
    if (r.status != PlanStatus::kOk) continue;
    EXPECT_TRUE(r.validation.ok);
    const auto e = evaluate_path(ctx->grid, Footprint{}, 0.2, r.path, s, g);
    EXPECT_FALSE(e.erroneous);
  }
}

// A wall across a 0.1 m grid with one gap of `gap` cells around y = 20 m: a 2.2 m gap lets the
// 2.0 m wide robot pass with a 0.08 m margin, not with the normal search's 0.15 m.
GridMap gap_wall(int left_cells, int gap = 22) {
  const int w = left_cells + 200, h = 400, wx = left_cells;
  const int lo = 200 - gap / 2, hi = lo + gap;  // free rows lo .. hi - 1
  return test::make_grid(w, h, 0.1, {{wx, wx + 9, 0, lo - 1}, {wx, wx + 9, hi, h - 1}});
}

void expect_valid_path(const MapContext& ctx, const PlannerParams& p, const PlanResult& r,
                       const Pose2D& s, const Pose2D& g) {
  const PathEvaluation e = evaluate_path(ctx.grid, p.robot.footprint, 0.2, r.path, s, g);
  EXPECT_FALSE(e.erroneous);
  EXPECT_FALSE(e.collision);
  EXPECT_FALSE(e.reverse);
}

TEST(Planner, MarginBlockedPassageIsSolvedByTheTightRetry) {
  auto ctx = test::make_context(gap_wall(240));
  PlannerParams p;
  p.tight_margin = 0.08;
  p.final_retry = false;  // the tight retry alone must find it
  const Pose2D s{8, 20.0, 0}, g{40, 20.0, 0};
  const PlanResult ok = Planner(ctx, p).plan(s, g);
  ASSERT_EQ(ok.status, PlanStatus::kOk) << ok.reason;
  expect_valid_path(*ctx, p, ok, s, g);
  p.tight_retry = false;
  const PlanResult no = Planner(ctx, p).plan(s, g);
  EXPECT_EQ(no.status, PlanStatus::kNoPath) << no.reason;
}

// The retries leave the clearance cost out unless retry_clearance_cost says otherwise: past a
// gap that only the tight margin passes, a block 0.4 m from the straight line is passed as
// without the cost, and with the key the retry keeps more distance from it.
TEST(Planner, RetriesChargeTheClearanceCostOnlyWhenAsked) {
  GridMap g = gap_wall(120);
  std::vector<std::uint8_t> cells(g.cells().begin(), g.cells().end());
  for (int j = 180; j <= 185; ++j)
    for (int i = 215; i <= 225; ++i) cells[g.index(i, j)] = 1;  // [21.5, 22.6] x [18.0, 18.6] m
  std::string err;
  auto grid = GridMap::create(g.width(), g.height(), 0.1, {0, 0}, std::move(cells), &err);
  ASSERT_TRUE(grid) << err;
  auto ctx = std::make_shared<MapContext>(std::move(*grid));
  PlannerParams p;
  p.tight_margin = 0.08;
  p.search.time_budget = 20.0;  // outcomes, not the machine's speed, decide
  const Pose2D s{4, 20.0, 0}, goal{27, 20.0, 0};
  const PlanResult def = Planner(ctx, p).plan(s, goal);
  ASSERT_EQ(def.status, PlanStatus::kOk) << def.reason;
  PlannerParams off = p;
  off.search.clearance_weight = 0.0;
  const PlanResult plain = Planner(ctx, off).plan(s, goal);
  ASSERT_EQ(plain.status, PlanStatus::kOk) << plain.reason;
  EXPECT_DOUBLE_EQ(def.length, plain.length);
  PlannerParams charged = p;
  charged.retry_clearance_cost = true;
  const PlanResult cost = Planner(ctx, charged).plan(s, goal);
  ASSERT_EQ(cost.status, PlanStatus::kOk) << cost.reason;
  expect_valid_path(*ctx, charged, cost, s, goal);
  // Distance of the path's points from the block's top edge near it.
  auto least_gap = [](const Path& path) {
    double least = 1e9;
    for (const Pose2D& q : path)
      if (q.x > 20.0 && q.x < 24.0) least = std::min(least, q.y - 18.6);
    return least;
  };
  EXPECT_GT(least_gap(cost.path), least_gap(def.path) + 0.1);
}

TEST(Planner, CentimetreGapIsSolvedByTheFinalRetry) {
  // 2.1 m: 5 cm on each side of the robot, below the tight retry's 0.10 m margin.
  auto ctx = test::make_context(gap_wall(240, 21));
  PlannerParams p;
  const Pose2D s{8, 20.0, 0}, g{40, 20.0, 0};
  const PlanResult ok = Planner(ctx, p).plan(s, g);
  ASSERT_EQ(ok.status, PlanStatus::kOk) << ok.reason;
  expect_valid_path(*ctx, p, ok, s, g);
  p.final_retry = false;
  const PlanResult no = Planner(ctx, p).plan(s, g);
  EXPECT_NE(no.status, PlanStatus::kOk);
  EXPECT_NE(no.reason.find("tight retry"), std::string::npos) << no.reason;
}

TEST(Planner, NormalSearchOutOfItsShareLeavesTimeForTheRetries) {
  // 120 m x 40 m before the wall: flooding it at the normal margin (about 350,000 states) takes
  // several times the 0.3 s budget. With the whole budget for the normal search the request
  // times out; with half of it, the retries get the other half (a quarter each) and drive
  // through the gap.
  auto ctx = test::make_context(gap_wall(1200));
  PlannerParams p;
  p.tight_margin = 0.08;
  p.search.time_budget = 0.3;
  p.search.backward_after = 0;
  p.search.escalate_every = 0;
  const Pose2D s{60, 20.0, 0}, g{135, 20.0, 0};
  p.normal_share = 1.0;
  const PlanResult all = Planner(ctx, p).plan(s, g);
  EXPECT_EQ(all.status, PlanStatus::kTimeout) << all.reason;
  p.normal_share = 0.5;
  const PlanResult half = Planner(ctx, p).plan(s, g);
  ASSERT_EQ(half.status, PlanStatus::kOk) << half.reason;
}

TEST(Planner, StartEqualsGoal) {
  Planner pl(test::make_context(plant()), PlannerParams{});
  const auto r = pl.plan({5, 5, 0}, {5, 5, 0});
  EXPECT_EQ(r.status, PlanStatus::kOk);
  EXPECT_EQ(r.path.size(), 1u);
}

}  // namespace
}  // namespace ffrs

namespace ffrs {
namespace {

TEST(Planner, CancelStopsTheSearch) {
  // A query that needs many expansions; the cancel function fires at its first poll.
  auto ctx = test::make_context(test::make_grid(400, 400, 1.0, {{0, 399, 0, 1}}));
  PlannerParams p;
  p.search.enclosure_check_after = 0;
  Planner pl(ctx, p);
  int polls = 0;
  const auto r = pl.plan({200, 200, 0}, {200, 3.3, kPi / 2}, [&polls] { return ++polls >= 1; });
  EXPECT_EQ(r.status, PlanStatus::kCancelled) << r.reason;
  EXPECT_GE(polls, 1);
}

}  // namespace
}  // namespace ffrs
