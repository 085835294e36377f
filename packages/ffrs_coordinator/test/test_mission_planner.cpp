// Whole missions on the repository's petrochemical plant map (config/maps/petrochem.yaml) and on
// small synthetic maps. Every route is re-checked with the core's independent path checker
// (evaluate_path), the hose with the bench curvature formula of ffrs_io.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "ffrs_coordinator/geometry.hpp"
#include "ffrs_coordinator/mission_planner.hpp"
#include "ffrs_core/path_metrics.hpp"
#include "ffrs_io/curvature.hpp"
#include "ffrs_io/map_io.hpp"
#include "test_maps.hpp"

namespace fc = ffrs::coordinator;
using ffrs::Footprint;
using ffrs::GridMap;
using ffrs::kPi;
using ffrs::MapContext;
using ffrs::Path;
using ffrs::Point2;
using ffrs::Pose2D;

namespace {

double deg(double d) { return d * kPi / 180.0; }

using ffrs::coordinator::test::plant_map;

// Shooter in the staging yard at the default demo start, the hose robot 6 m behind it.
fc::MissionRequest mission(Pose2D target, Point2 source) {
  fc::MissionRequest r;
  r.mission_id = "test";
  r.shooter_pose = {20.0, 10.0, deg(90)};
  r.hose_pose = {20.0, 4.0, deg(90)};
  r.target = target;
  r.water_source = source;
  return r;
}

// Independent route check (bench README metrics): no erroneous point, collision, reverse,
// coarse segment or position error, and the exact end pose.
void expect_valid_route(const GridMap& map, const Footprint& f, const Path& p, const Pose2D& a,
                        const Pose2D& b, const char* what) {
  SCOPED_TRACE(what);
  ASSERT_GE(p.size(), 2u);
  const ffrs::PathEvaluation e = ffrs::evaluate_path(map, f, 0.2, p, a, b);
  EXPECT_FALSE(e.erroneous);
  EXPECT_EQ(e.erroneous_points, 0) << "max kappa " << e.max_kappa;
  EXPECT_FALSE(e.collision) << "segment " << e.first_collision_segment;
  EXPECT_FALSE(e.reverse);
  EXPECT_FALSE(e.coarse) << e.max_segment;
  EXPECT_LE(e.max_segment, 1.0);
  EXPECT_LT(e.start_pos_err, 1e-6);
  EXPECT_LT(e.goal_pos_err, 1e-6);
  EXPECT_LT(e.start_heading_err_deg, 6.0);
  EXPECT_LT(e.goal_heading_err_deg, 6.0);
}

double max_gap_sample(const fc::Schedule& s, bool want_max) {
  double v = want_max ? -1e9 : 1e9;
  for (const auto& x : s.samples)
    if (x.joined) v = want_max ? std::max(v, x.gap) : std::min(v, x.gap);
  return v;
}

// Every property of a planned mission the issue asks for, checked from the outputs.
void expect_good_plan(const fc::MissionPlan& p, const fc::MissionRequest& r,
                      const fc::MissionPlannerConfig& cfg, const GridMap& map) {
  ASSERT_EQ(p.state, fc::MissionState::kPlanned) << p.reason;
  EXPECT_EQ(p.rejection, fc::Rejection::kNone);
  const Footprint& fs = cfg.shooter_robot.footprint;
  const Footprint& fh = cfg.hose_robot.footprint;

  // 1. Shooter route to the exact target pose and heading.
  expect_valid_route(map, fs, p.shooter_route, r.shooter_pose, r.target, "shooter route");
  const ffrs::PathEvaluation es =
      ffrs::evaluate_path(map, fs, 0.2, p.shooter_route, r.shooter_pose, r.target);
  EXPECT_LT(es.goal_heading_err_deg, 1.0);
  EXPECT_DOUBLE_EQ(p.shooter_route.back().x, r.target.x);
  EXPECT_DOUBLE_EQ(p.shooter_route.back().y, r.target.y);
  EXPECT_NEAR(ffrs::normalize_angle(p.shooter_route.back().yaw - r.target.yaw), 0.0, 1e-9);

  // 2. Hose robot route: valid, ends on the shooter's route at the chosen gap behind it,
  //    and follows the shooter's route exactly after the junction.
  expect_valid_route(map, fh, p.hose_route, r.hose_pose, p.hose_stop, "hose robot route");
  const auto ss = fc::arc_lengths(p.shooter_route);
  EXPECT_GE(p.stop_gap, r.gap_min - 1e-9);
  EXPECT_LE(p.stop_gap, r.gap_max + 1e-9);
  const Pose2D on_route = fc::pose_at(p.shooter_route, ss, ss.back() - p.stop_gap);
  EXPECT_LT(std::hypot(on_route.x - p.hose_stop.x, on_route.y - p.hose_stop.y), 1e-6);
  EXPECT_DOUBLE_EQ(p.hose_route.back().x, p.hose_stop.x);
  EXPECT_DOUBLE_EQ(p.hose_route.back().y, p.hose_stop.y);
  const auto hs = fc::arc_lengths(p.hose_route);
  for (double u = p.join_hose_s; u <= hs.back(); u += 0.37) {
    const Pose2D a = fc::pose_at(p.hose_route, hs, u);
    const Pose2D b = fc::pose_at(p.shooter_route, ss, p.join_route_s + u - p.join_hose_s);
    ASSERT_LT(std::hypot(a.x - b.x, a.y - b.y), 1e-6) << "off the shooter's route at " << u;
  }

  // Footprints at the target: apart from each other, and from the map.
  const auto rs = fc::footprint_rect(fs, r.target), rh = fc::footprint_rect(fh, p.hose_stop);
  EXPECT_FALSE(fc::rects_overlap(rs, rh));
  EXPECT_GE(fc::rect_separation(rs, rh), cfg.robot_clearance - 1e-9);
  EXPECT_FALSE(ffrs::footprint_collides(map, fs, r.target));
  EXPECT_FALSE(ffrs::footprint_collides(map, fh, p.hose_stop));

  // 3. Schedule: the gap along the route within the limits at every joined sample; the
  //    footprints never overlap; both robots end at their route ends.
  const fc::Schedule& sc = p.schedule;
  ASSERT_TRUE(sc.ok) << sc.reason;
  ASSERT_GE(sc.samples.size(), 2u);
  int joined = 0;
  for (std::size_t i = 0; i < sc.samples.size(); ++i) {
    const auto& x = sc.samples[i];
    if (i > 0) {
      EXPECT_NEAR(x.t - sc.samples[i - 1].t, sc.dt, 1e-9);
      EXPECT_GE(x.s_shooter, sc.samples[i - 1].s_shooter - 1e-12);
      EXPECT_GE(x.s_hose, sc.samples[i - 1].s_hose - 1e-12);
    }
    EXPECT_NEAR(x.gap, x.s_shooter - (p.join_route_s + x.s_hose - p.join_hose_s), 1e-9);
    if (x.s_hose >= p.join_hose_s) {
      ++joined;
      ASSERT_TRUE(x.joined);
      ASSERT_GE(x.gap, r.gap_min - 1e-9) << "t " << x.t;
      ASSERT_LE(x.gap, r.gap_max + 1e-9) << "t " << x.t;
    }
    const auto a = fc::footprint_rect(fs, fc::pose_at(p.shooter_route, ss, x.s_shooter));
    const auto b = fc::footprint_rect(fh, fc::pose_at(p.hose_route, hs, x.s_hose));
    ASSERT_FALSE(fc::rects_overlap(a, b)) << "robots meet at t " << x.t;
    if (x.t < sc.hose_start_delay - 1e-9) {
      ASSERT_EQ(x.s_hose, 0.0);
    }
  }
  EXPECT_GT(joined, 10);
  EXPECT_NEAR(sc.samples.back().s_shooter, ss.back(), 1e-9);
  EXPECT_NEAR(sc.samples.back().s_hose, hs.back(), 1e-9);
  EXPECT_NEAR(sc.samples.back().gap, p.stop_gap, 1e-6);
  EXPECT_GE(max_gap_sample(sc, false), r.gap_min - 1e-9);
  EXPECT_LE(max_gap_sample(sc, true), r.gap_max + 1e-9);

  // 4. Rollback: valid on the map, and its footprint never touches the shooter at the target.
  expect_valid_route(map, fh, p.rollback_route, p.hose_stop, p.rollback_goal, "rollback");
  for (std::size_t i = 0; i + 1 < p.rollback_route.size(); ++i) {
    const Pose2D& a = p.rollback_route[i];
    const Pose2D& b = p.rollback_route[i + 1];
    const double yaw = std::atan2(b.y - a.y, b.x - a.x);
    for (double u = 0; u <= 1.0; u += 0.25) {
      const Pose2D q{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), yaw};
      ASSERT_FALSE(fc::rects_overlap(rs, fc::footprint_rect(fh, q))) << "rollback point " << i;
    }
  }

  // 5. Laid hose: from the coupling, bend limit everywhere (bench formula), on free cells, out
  //    of the shooter, ends near the source, fits the hose with the slack.
  const Path& hose = p.laid_hose.points;
  ASSERT_TRUE(p.laid_hose.ok) << p.laid_hose.reason;
  ASSERT_GE(hose.size(), 3u);
  const Point2 c = fc::coupling_point(fs, r.target);
  EXPECT_NEAR(hose.front().x, c.x, 1e-9);
  EXPECT_NEAR(hose.front().y, c.y, 1e-9);
  double kmax = 0.0;
  for (double k : ffrs::io::discrete_curvature(hose)) kmax = std::max(kmax, k);
  EXPECT_LT(kmax, 0.2);
  EXPECT_LT(p.laid_hose.max_menger, 0.2);
  for (std::size_t i = 0; i + 1 < hose.size(); ++i) {
    const double len = std::hypot(hose[i + 1].x - hose[i].x, hose[i + 1].y - hose[i].y);
    // The connection is cut in pieces of at most max_piece; on the track the hose follows the
    // rollback's points, 0.5 m apart before smoothing, which moves them along the path too.
    EXPECT_LE(len, i < p.laid_hose.connection_points ? cfg.hose.max_piece + 1e-9 : 0.55);
    for (double u = 0; u <= 1.0; u += 0.1) {
      const double x = hose[i].x + u * (hose[i + 1].x - hose[i].x);
      const double y = hose[i].y + u * (hose[i + 1].y - hose[i].y);
      ASSERT_FALSE(map.blocked(map.cell_x(x), map.cell_y(y))) << "hose point " << i;
      if (i > 0 || u > 0) {
        const fc::OrientedRect inner{rs.center, rs.yaw, rs.half_length - 1e-6,
                                     rs.half_width - 1e-6};
        ASSERT_FALSE(fc::rect_contains(inner, {x, y})) << "hose through the shooter at " << i;
      }
    }
  }
  EXPECT_FALSE(fc::polyline_self_intersects(hose)) << "the hose crosses itself";
  const double hose_len = fc::path_length(hose);
  EXPECT_NEAR(p.hose_laid, hose_len, 1e-9);
  EXPECT_NEAR(p.hose_used, hose_len + 2.0 * cfg.hose_end_slack, 1e-9);
  EXPECT_LE(p.hose_used, (r.hose_length > 0 ? r.hose_length : 300.0) + 1e-9);
  EXPECT_LE(std::hypot(hose.back().x - r.water_source.x, hose.back().y - r.water_source.y),
            cfg.source_tolerance + 1e-9);
  EXPECT_NEAR(p.hose_end_distance,
              std::hypot(hose.back().x - r.water_source.x, hose.back().y - r.water_source.y), 1e-9);
  // The hose lies along the rollback track after its touchdown point.
  const Path& rb = p.rollback_route;
  const std::size_t k = p.laid_hose.touchdown_index;
  ASSERT_EQ(hose.size(), p.laid_hose.connection_points + rb.size() - k);
  for (std::size_t i = k; i < rb.size(); ++i) {
    ASSERT_DOUBLE_EQ(hose[p.laid_hose.connection_points + i - k].x, rb[i].x);
    ASSERT_DOUBLE_EQ(hose[p.laid_hose.connection_points + i - k].y, rb[i].y);
  }
  if (r.water_source_has_heading) {
    EXPECT_NEAR(ffrs::normalize_angle(p.rollback_goal.yaw - r.water_source_yaw), 0.0, 1e-9);
  }

  // Figures.
  EXPECT_NEAR(p.shooter_length, ss.back(), 1e-9);
  EXPECT_NEAR(p.hose_route_length, hs.back(), 1e-9);
  EXPECT_NEAR(p.rollback_length, fc::path_length(rb), 1e-9);
  EXPECT_NEAR(p.rollback_time, p.rollback_length / r.hose_speed, 1e-9);
  EXPECT_NEAR(p.mission_time, p.approach_time + p.rollback_time, 1e-9);
  EXPECT_GT(p.timing.total_ms, 0.0);  // reported (its figures are benchmarks', not a test's)
}

class PlantMission : public ::testing::Test {
 protected:
  fc::MissionPlannerConfig cfg = fc::test::config();
  std::unique_ptr<fc::MissionPlanner> mp;
  void SetUp() override {
    mp = std::make_unique<fc::MissionPlanner>(plant_map(), cfg);
    ASSERT_TRUE(mp->config_error().empty()) << mp->config_error();
  }
  const GridMap& map() const { return plant_map()->grid; }
};

}  // namespace

TEST_F(PlantMission, DefaultMissionIsPlannedWithEveryConstraint) {
  const fc::MissionRequest r = mission({150, 30, deg(0)}, {40, 8});
  const fc::MissionPlan p = mp->plan(r);
  expect_good_plan(p, r, cfg, map());
  // Stop gap: gap_min + margin (10 m), snapped to a route point at or behind it.
  EXPECT_GE(p.stop_gap, 10.0 - 1e-9);
  EXPECT_LT(p.stop_gap, 10.0 + 0.6);
  // The hose robot stands right behind the shooter: it joins at the shooter's start pose.
  EXPECT_NEAR(p.join_route_s, 0.0, 1e-12);
  EXPECT_GE(p.hose_spare, 0.0);
}

struct Case {
  const char* name;
  Pose2D target;
  Point2 source;
  double source_yaw_deg;  // NaN: no heading
  double v_shooter, v_hose;
  Pose2D hose_pose;
};

class PlantMissions : public PlantMission, public ::testing::WithParamInterface<Case> {};

TEST_P(PlantMissions, PlannedWithEveryConstraint) {
  const Case& c = GetParam();
  fc::MissionRequest r = mission(c.target, c.source);
  r.hose_pose = c.hose_pose;
  r.shooter_speed = c.v_shooter;
  r.hose_speed = c.v_hose;
  if (!std::isnan(c.source_yaw_deg)) {
    r.water_source_has_heading = true;
    r.water_source_yaw = deg(c.source_yaw_deg);
  }
  const fc::MissionPlan p = mp->plan(r);
  expect_good_plan(p, r, cfg, map());
}

INSTANTIATE_TEST_SUITE_P(
    Missions, PlantMissions,
    ::testing::Values(
        Case{"north_facing", {120, 60, deg(90)}, {45, 12}, NAN, 1.0, 1.0, {20, 4, deg(90)}},
        Case{"south_facing", {200, 40, deg(-90)}, {30, 15}, NAN, 1.0, 1.0, {20, 4, deg(90)}},
        Case{"west_facing", {100, 10, deg(180)}, {50, 6}, NAN, 1.0, 1.0, {20, 4, deg(90)}},
        Case{"source_heading", {170, 70, deg(45)}, {35, 10}, 180.0, 1.0, 1.0, {20, 4, deg(90)}},
        Case{"fast_hose_robot", {150, 30, deg(0)}, {40, 8}, NAN, 0.8, 1.5, {20, 4, deg(90)}},
        Case{"slow_hose_robot", {150, 30, deg(0)}, {40, 8}, NAN, 1.5, 0.7, {20, 4, deg(90)}},
        Case{"hose_robot_beside", {150, 30, deg(0)}, {40, 8}, NAN, 1.0, 1.0, {12, 8, deg(0)}},
        Case{"paper_target", {262, 118, deg(-90)}, {40, 8}, NAN, 1.0, 1.0, {20, 4, deg(90)}}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

TEST_F(PlantMission, TargetFacingBackTurnsRoundThroughAViaPose) {
  // The shooter faces west at the target, its rear away from the water source behind it: the
  // direct rollback wraps round the shooter too tightly for the hose (5 m bend radius); turning
  // round through a via pose behind the coupling gives a valid hose. (The planner's path shapes
  // decide which targets need the via pose, so a planner change can move this case; this one
  // is the fixed mission 3 of ffrs_mission_bench.)
  const fc::MissionRequest r = mission({100, 10, deg(180)}, {50, 6});
  const fc::MissionPlan p = mp->plan(r);
  expect_good_plan(p, r, cfg, map());
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_NE(p.notes[0].find("no turn-around fits"), std::string::npos) << p.notes[0];
  EXPECT_NEAR(p.stop_gap, 10.5, 0.5);  // the same stop, not a wider gap
  // Without the via pose (no candidates) the mission is rejected for the turn-around.
  fc::MissionPlannerConfig no_via = cfg;
  no_via.via_candidates = 0;
  fc::MissionPlanner direct(plant_map(), no_via);
  const fc::MissionPlan q = direct.plan(r);
  EXPECT_EQ(q.rejection, fc::Rejection::kNoTurnAround) << q.reason;
}

TEST_F(PlantMission, TooShortHoseIsRejectedWithTheShortfall) {
  fc::MissionRequest r = mission({150, 30, deg(0)}, {40, 8});
  const fc::MissionPlan ok = mp->plan(r);
  ASSERT_EQ(ok.state, fc::MissionState::kPlanned) << ok.reason;
  r.hose_length = 50.0;
  const fc::MissionPlan p = mp->plan(r);
  EXPECT_EQ(p.state, fc::MissionState::kRejected);
  EXPECT_EQ(p.rejection, fc::Rejection::kHoseTooShort);
  const std::string key = "hose too short by ";
  ASSERT_EQ(p.reason.rfind(key, 0), 0u) << p.reason;
  const double shortfall = std::atof(p.reason.c_str() + key.size());
  EXPECT_NEAR(shortfall, p.hose_used - 50.0, 0.051) << p.reason;
  EXPECT_NEAR(p.hose_used, ok.hose_used, 1e-9);  // same geometry, same hose needed
  EXPECT_GT(shortfall, 50.0);
  // Exactly enough hose passes.
  r.hose_length = ok.hose_used + 1e-6;
  EXPECT_EQ(mp->plan(r).state, fc::MissionState::kPlanned);
  r.hose_length = ok.hose_used - 0.1;
  EXPECT_EQ(mp->plan(r).rejection, fc::Rejection::kHoseTooShort);
}

TEST_F(PlantMission, DefaultHoseLengthIs300m) {
  // The paper's target from the staging yard needs about 290 m of hose: it fits 300 m (the
  // default, also for hose_length 0 as in ffrs_msgs/Mission) but not 250 m.
  fc::MissionRequest r = mission({262, 118, deg(-90)}, {40, 8});
  r.hose_length = 0.0;
  const fc::MissionPlan p = mp->plan(r);
  ASSERT_EQ(p.state, fc::MissionState::kPlanned) << p.reason;
  EXPECT_GT(p.hose_used, 250.0);
  EXPECT_LE(p.hose_used, 300.0);
  r.hose_length = 250.0;
  EXPECT_EQ(mp->plan(r).rejection, fc::Rejection::kHoseTooShort);
}

TEST_F(PlantMission, TargetInsideABuildingIsRejected) {
  const fc::MissionPlan p = mp->plan(mission({52, 30, deg(0)}, {40, 8}));
  EXPECT_EQ(p.state, fc::MissionState::kRejected);
  EXPECT_EQ(p.rejection, fc::Rejection::kShooterRouteInfeasible);
  EXPECT_EQ(p.reason.rfind("shooter route infeasible: goal_in_collision", 0), 0u) << p.reason;
}

TEST_F(PlantMission, TargetInTheUnknownCourtyardIsRejected) {
  // The courtyard of the hollow building at (22..36, 22..37) is unknown space (blocked).
  const fc::MissionPlan p = mp->plan(mission({29, 28, deg(90)}, {40, 8}));
  EXPECT_EQ(p.state, fc::MissionState::kRejected);
  EXPECT_EQ(p.rejection, fc::Rejection::kShooterRouteInfeasible);
  EXPECT_EQ(p.reason.rfind("shooter route infeasible: goal_in_collision", 0), 0u) << p.reason;
}

TEST_F(PlantMission, WaterSourceInsideAnObstacleIsRejected) {
  const fc::MissionPlan p = mp->plan(mission({150, 30, deg(0)}, {52, 30}));
  EXPECT_EQ(p.state, fc::MissionState::kRejected);
  EXPECT_EQ(p.rejection, fc::Rejection::kWaterSourceUnreachable);
  EXPECT_NE(p.reason.find("inside an obstacle"), std::string::npos) << p.reason;
  EXPECT_EQ(p.timing.core_plans, 0);  // rejected before any planning
}

TEST_F(PlantMission, SourceNextToAWallUsesANearbyPose) {
  // 0.4 m from the building's wall (x = 22 m): no footprint fits at the exact point, one within
  // 2 m does.
  fc::MissionRequest r = mission({150, 30, deg(0)}, {21.6, 30.0});
  const fc::MissionPlan p = mp->plan(r);
  expect_good_plan(p, r, cfg, map());
  EXPECT_GT(std::hypot(p.rollback_goal.x - 21.6, p.rollback_goal.y - 30.0), 0.1);
}

TEST_F(PlantMission, NarrowGapLimitsUseTheMiddle) {
  fc::MissionRequest r = mission({150, 30, deg(0)}, {40, 8});
  r.gap_min = 8.0;
  r.gap_max = 9.0;  // gap_min + margin (10 m) does not fit: 8.5 m, snapped behind
  const fc::MissionPlan p = mp->plan(r);
  expect_good_plan(p, r, cfg, map());
  EXPECT_GE(p.stop_gap, 8.5 - 1e-9);
  EXPECT_LE(p.stop_gap, 9.0 + 1e-9);
}

TEST_F(PlantMission, BadRequestsAreRejected) {
  fc::MissionRequest r = mission({150, 30, deg(0)}, {40, 8});
  r.gap_min = 25.0;
  r.gap_max = 8.0;
  EXPECT_EQ(mp->plan(r).rejection, fc::Rejection::kInvalidRequest);
  r = mission({150, 30, deg(0)}, {40, 8});
  r.hose_speed = 0.0;
  EXPECT_EQ(mp->plan(r).rejection, fc::Rejection::kInvalidRequest);
  r = mission({150, 30, deg(0)}, {40, 8});
  r.target.x = NAN;
  EXPECT_EQ(mp->plan(r).rejection, fc::Rejection::kInvalidRequest);
  r = mission({150, 30, deg(0)}, {400, 8});
  const fc::MissionPlan p = mp->plan(r);
  EXPECT_EQ(p.rejection, fc::Rejection::kWaterSourceUnreachable);
  EXPECT_NE(p.reason.find("outside the map"), std::string::npos) << p.reason;
}

TEST_F(PlantMission, CancelStopsPlanning) {
  const fc::MissionPlan p = mp->plan(mission({150, 30, deg(0)}, {40, 8}), [] { return true; });
  EXPECT_EQ(p.state, fc::MissionState::kRejected);
  EXPECT_EQ(p.rejection, fc::Rejection::kCancelled);
}

TEST_F(PlantMission, ExhaustiveHeadingSearchIsNeverShorterByMuch) {
  fc::MissionPlannerConfig ex = cfg;
  ex.source_heading_exhaustive = true;
  fc::MissionPlanner full(plant_map(), ex);
  for (const Pose2D& t :
       {Pose2D{150, 30, 0}, Pose2D{120, 60, deg(90)}, Pose2D{200, 40, deg(-90)}}) {
    const fc::MissionRequest r = mission(t, {40, 8});
    const fc::MissionPlan g = mp->plan(r), e = full.plan(r);
    ASSERT_EQ(g.state, fc::MissionState::kPlanned) << g.reason;
    ASSERT_EQ(e.state, fc::MissionState::kPlanned) << e.reason;
    // The guided search is never longer by much. (Neither is guaranteed the shortest hose: a
    // rollback plan minimises the path's cost, clearance included, not the hose it leaves, and
    // a plan cut short by the guided search's smaller budget can leave a shorter one.)
    EXPECT_LE(g.hose_used, e.hose_used + 5.0);
    EXPECT_LE(g.timing.core_plans, e.timing.core_plans);
  }
}

TEST(MissionConfig, InvalidConfigurationRejectsEveryMission) {
  fc::MissionPlannerConfig cfg = fc::test::config();
  cfg.source_headings = 0;
  fc::MissionPlanner mp(plant_map(), cfg);
  EXPECT_FALSE(mp.config_error().empty());
  const fc::MissionPlan p = mp.plan(mission({150, 30, 0}, {40, 8}));
  EXPECT_EQ(p.rejection, fc::Rejection::kInvalidRequest);
  EXPECT_NE(p.reason.find("source_headings"), std::string::npos) << p.reason;
  EXPECT_STREQ(fc::to_string(fc::MissionState::kSuperseded), "superseded");
  EXPECT_EQ(static_cast<int>(fc::MissionState::kRejected), 3);  // ffrs_msgs/MissionStatus
  fc::MissionPlannerConfig bad_budget = fc::test::config();
  bad_budget.rollback_improve_min_budget = -0.01;
  std::string why;
  EXPECT_FALSE(fc::validate(bad_budget, &why));
  EXPECT_NE(why.find("time budgets"), std::string::npos) << why;
  EXPECT_TRUE(fc::validate(fc::test::config(), &why)) << why;
}

// ---- synthetic map: a dead-end corridor too narrow to turn in

namespace {

// 130 x 40 m: an open yard x < 40, a 7 m wide dead-end corridor y in [17, 24) to x = 120, an
// enclosed free room [60, 80) x [27, 37), walls elsewhere.
std::shared_ptr<const MapContext> corridor_map() {
  const int w = 130, h = 40;
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(w) * h, 1);
  for (int j = 1; j < h - 1; ++j)
    for (int i = 1; i < w - 1; ++i) {
      const bool yard = i < 40;
      const bool corridor = i < 120 && j >= 17 && j < 24;  // cells 17..23: 7 m
      const bool room = i >= 60 && i < 80 && j >= 27 && j < 37;
      if (yard || corridor || room) cells[static_cast<std::size_t>(j) * w + i] = 0;
    }
  std::string err;
  auto g = GridMap::create(w, h, 1.0, {0, 0}, cells, &err);
  EXPECT_TRUE(g) << err;
  return std::make_shared<const MapContext>(std::move(*g));
}

}  // namespace

TEST(CorridorMission, NoTurnAroundAtADeadEndIsRejected) {
  auto ctx = corridor_map();
  fc::MissionPlannerConfig cfg = fc::test::config();
  fc::MissionPlanner mp(ctx, cfg);
  fc::MissionRequest r;
  r.shooter_pose = {20, 20.5, 0};
  r.hose_pose = {12, 20.5, 0};
  r.target = {110, 20.5, 0};
  r.water_source = {20, 32};
  const fc::MissionPlan p = mp.plan(r);
  EXPECT_EQ(p.state, fc::MissionState::kRejected);
  EXPECT_EQ(p.rejection, fc::Rejection::kNoTurnAround) << p.reason;
  EXPECT_EQ(p.reason.rfind("no turn-around fits at the target: ", 0), 0u) << p.reason;
  // Both routes existed: it is the turn that fails.
  EXPECT_FALSE(p.shooter_route.empty());
  // The same mission with the target in the yard, where the robots can turn, is planned.
  r.target = {30, 28, 0};
  r.water_source = {6, 6};
  const fc::MissionPlan q = mp.plan(r);
  expect_good_plan(q, r, cfg, ctx->grid);
}

TEST(CorridorMission, EnclosedTargetIsRejected) {
  fc::MissionPlanner mp(corridor_map(), fc::test::config());
  fc::MissionRequest r;
  r.shooter_pose = {20, 20.5, 0};
  r.hose_pose = {12, 20.5, 0};
  r.target = {70, 31, 0};  // free, but walled in
  r.water_source = {20, 32};
  const fc::MissionPlan p = mp.plan(r);
  EXPECT_EQ(p.rejection, fc::Rejection::kShooterRouteInfeasible) << p.reason;
  EXPECT_EQ(p.reason.rfind("shooter route infeasible: no_path", 0), 0u) << p.reason;
}

TEST(CorridorMission, EnclosedWaterSourceIsRejected) {
  fc::MissionPlanner mp(corridor_map(), fc::test::config());
  fc::MissionRequest r;
  r.shooter_pose = {20, 20.5, 0};
  r.hose_pose = {12, 20.5, 0};
  r.target = {30, 28, 0};
  r.water_source = {70, 31};  // a free cell in the walled-in room
  const fc::MissionPlan p = mp.plan(r);
  EXPECT_EQ(p.rejection, fc::Rejection::kWaterSourceUnreachable) << p.reason;
  EXPECT_EQ(p.reason.rfind("water source unreachable: ", 0), 0u) << p.reason;
  EXPECT_EQ(p.reason.find("inside an obstacle"), std::string::npos) << p.reason;
  EXPECT_FALSE(p.shooter_route.empty());  // the routes were fine
}
