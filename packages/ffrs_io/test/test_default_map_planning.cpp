// Planner regressions on the default map shipped in the repository (config/maps/petrochem.yaml,
// the map of public-petrochem).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "ffrs_core/path_metrics.hpp"
#include "ffrs_core/planner.hpp"
#include "ffrs_io/map_io.hpp"

namespace ffrs::io {
namespace {

double deg(double d) { return d * kPi / 180.0; }

std::shared_ptr<const MapContext> load_context(const std::string& yaml) {
  std::string err;
  auto map = load_map_yaml(yaml, &err);
  EXPECT_TRUE(map) << err;
  return map ? std::make_shared<const MapContext>(std::move(*map)) : nullptr;
}

/// The independent metrics module finds no erroneous point, collision or reverse motion.
void expect_valid(const MapContext& ctx, const PlannerParams& p, const PlanResult& r,
                  const Pose2D& s, const Pose2D& g) {
  const PathEvaluation e = evaluate_path(ctx.grid, p.robot.footprint, 0.2, r.path, s, g);
  EXPECT_FALSE(e.erroneous);
  EXPECT_FALSE(e.collision);
  EXPECT_FALSE(e.reverse);
}

TEST(DefaultMapPlanning, FinerRetryHeadingBinsLeaveAWallThatCoarseBinsDoNot) {
  // Query 335 of a generated petrochem site (ffrs_sitegen.py --kind petrochem --seed 11): the
  // start faces a process block about 0.5 m away, so the robot must turn away at once. With the
  // search's 72 heading bins every stage explores its few states without a way out (a primitive
  // that leads nowhere takes the bin of the one that leads out); retries at 144 bins find it.
  const auto ctx = load_context(std::string(FFRS_IO_TEST_DATA_DIR) + "/sitegen_petrochem_11.yaml");
  ASSERT_TRUE(ctx);
  const Pose2D s{88.5293, 55.1798, 2.440051}, g{144.8816, 19.8423, -2.286858};
  PlannerParams p;
  p.search.time_budget = 30.0;  // verdicts, not times (sanitizer builds)
  const PlanResult coarse = Planner(ctx, p).plan(s, g);
  EXPECT_EQ(coarse.status, PlanStatus::kNoPath) << coarse.reason;
  p.tight_heading_bins = 144;
  const PlanResult fine = Planner(ctx, p).plan(s, g);
  ASSERT_EQ(fine.status, PlanStatus::kOk) << fine.reason;
  expect_valid(*ctx, p, fine, s, g);
  p.tight_heading_bins = 4;  // out of range: a clear error, no search
  EXPECT_EQ(Planner(ctx, p).plan(s, g).status, PlanStatus::kInvalidInput);
}

TEST(DefaultMapPlanning, GoalReachableOnlyAlongAWallIsNotCalledEnclosed) {
  // public-petrochem query 47: the goal, heading -33 deg, 3.4 m from the site's west wall, can
  // only be entered down along the wall, 0.07 m from it, then a left turn at the retries'
  // largest radius (5.05 m). The retries' one-pose-per-bin enclosure check with the exact
  // footprint missed that lane and called the goal enclosed; with the footprint eroded by
  // enclosure_erosion it does not, and the final retry finds the path.
  const auto ctx = load_context(FFRS_IO_DEFAULT_MAP);
  ASSERT_TRUE(ctx);
  const Pose2D s{151.3522, 85.4987, deg(-176.71399230120855)};
  const Pose2D g{5.3772, 63.1972, deg(-32.89069952526442)};
  PlannerParams p;
  p.search.time_budget = 30.0;  // the verdict matters here, not the time (sanitizer builds)
  const PlanResult ok = Planner(ctx, p).plan(s, g);
  ASSERT_EQ(ok.status, PlanStatus::kOk) << ok.reason;
  expect_valid(*ctx, p, ok, s, g);
  p.enclosure_erosion = 0.0;
  const PlanResult before = Planner(ctx, p).plan(s, g);
  EXPECT_NE(before.status, PlanStatus::kOk);
  EXPECT_NE(before.reason.find("enclosed"), std::string::npos) << before.reason;
}

}  // namespace
}  // namespace ffrs::io
