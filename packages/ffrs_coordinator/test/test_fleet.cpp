// The fleet layer: progress along a route, hoses as obstacles, the assignment of pairs to fires
// and the replanning of invalidated missions on the petrochemical plant map
// (config/maps/petrochem.yaml). The hose-crossing checks recompute footprints here, without
// the fleet's rasterisation.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>

#include "ffrs_coordinator/fleet.hpp"
#include "ffrs_coordinator/geometry.hpp"
#include "ffrs_io/map_io.hpp"
#include "test_maps.hpp"

namespace fc = ffrs::coordinator;
using ffrs::GridMap;
using ffrs::kPi;
using ffrs::MapContext;
using ffrs::Path;
using ffrs::Point2;
using ffrs::Pose2D;

namespace {

double deg(double d) { return d * kPi / 180.0; }
constexpr double kInf = std::numeric_limits<double>::infinity();

using ffrs::coordinator::test::plant_map;

Path straight(double x0, double y0, double x1, double n) {
  Path p;
  for (int i = 0; i <= n; ++i) p.push_back({x0 + (x1 - x0) * i / n, y0, 0.0});
  return p;
}

std::vector<fc::PairSpec> pairs(int n) {
  std::vector<fc::PairSpec> out;
  for (int i = 0; i < n; ++i) {
    const std::string k = std::to_string(i + 1);
    out.push_back({"pair" + k, "shooter" + k, "hose" + k, {}, {}});
  }
  return out;
}

/// Least distance [m] from a point to the footprint rectangle of a pose (0 inside).
double footprint_distance(const ffrs::Footprint& f, const Pose2D& q, Point2 p) {
  const double c = std::cos(q.yaw), s = std::sin(q.yaw);
  const double dx = p.x - q.x, dy = p.y - q.y;
  const double u = c * dx + s * dy, v = -s * dx + c * dy;  // along, across
  const double du = std::max({-f.rear_overhang - u, u - f.front(), 0.0});
  const double dv = std::max(std::abs(v) - 0.5 * f.width, 0.0);
  return std::hypot(du, dv);
}

/// Least distance of the routes' footprints of `m` from the points of `hose`.
double clearance_to_hose(const fc::ActiveMission& m, const Path& hose) {
  const ffrs::Footprint f;
  double d = kInf;
  for (const Path* r : {&m.shooter, &m.hose, &m.rollback})
    for (const Pose2D& q : *r)
      for (const Pose2D& h : hose) d = std::min(d, footprint_distance(f, q, {h.x, h.y}));
  return d;
}

fc::MissionRequest target_mission(const std::string& id, Pose2D target, Point2 source) {
  fc::MissionRequest r;
  r.mission_id = id;
  r.target = target;
  r.water_source = source;
  return r;
}

}  // namespace

TEST(FleetTrack, ProgressAndDeviationAlongAStraightRoute) {
  const Path route = straight(0, 0, 20, 40);
  fc::RouteProgress p = fc::track_progress(route, {7.3, 0.4, 0.0}, 0.0);
  EXPECT_NEAR(p.s, 7.3, 1e-9);
  EXPECT_NEAR(p.deviation, 0.4, 1e-9);
  EXPECT_NEAR(p.length, 20.0, 1e-9);
  p = fc::track_progress(route, {25.0, 3.0, 0.0}, p.s);  // beyond the end: to the end point
  EXPECT_NEAR(p.s, 20.0, 1e-9);
  EXPECT_NEAR(p.deviation, std::hypot(5.0, 3.0), 1e-9);
  EXPECT_TRUE(std::isinf(fc::track_progress({}, {0, 0, 0}, 0).deviation));
}

TEST(FleetObstacles, HoseBandIsBlockedAndNothingElse) {
  const GridMap& g = plant_map()->grid;
  const Path hose = straight(100.0, 140.5, 120.0, 40);  // in the open north of the plant
  fc::FleetObstacles o;
  o.hoses.push_back({"p", "m", &hose});
  std::string err;
  auto b = fc::with_fleet_obstacles(g, o, 0.3, 0.3, &err);
  ASSERT_TRUE(b) << err;
  int added = 0;
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) {
      if (g.blocked(i, j) || !b->blocked(i, j)) continue;
      ++added;
      const Point2 c = g.cell_center(i, j);
      // Every added cell touches the band: its square is within 0.3 m of the polyline.
      const double dx = std::max({100.0 - c.x, c.x - 120.0, 0.0});
      EXPECT_LE(std::hypot(dx, c.y - 140.5) - 0.5 * std::sqrt(2.0), 0.3 + 1e-9);
    }
  for (const Pose2D& q : hose) EXPECT_TRUE(b->blocked(b->cell_x(q.x), b->cell_y(q.y)));
  EXPECT_GT(added, 40);
  EXPECT_LT(added, 21 * 4);
}

TEST(FleetAssign, TotalAndWorstObjectivesAndUnassignable) {
  // Fire 0: pair 0 10 s, pair 1 12 s; fire 1: pair 0 11 s, pair 1 30 s.
  const std::vector<std::vector<double>> c = {{10, 12}, {11, 30}};
  EXPECT_EQ(fc::assign_pairs(c, fc::AssignObjective::kTotal), (std::vector<int>{1, 0}));  // 23
  const std::vector<std::vector<double>> w = {{10, 25}, {11, 14}};
  // total: 10 + 14 = 24 (worst 14); the worst objective also picks it (14 < 25)
  EXPECT_EQ(fc::assign_pairs(w, fc::AssignObjective::kWorst), (std::vector<int>{0, 1}));
  // {0, 1}: total 31, worst 30; {1, 0}: total 35, worst 20.
  const std::vector<std::vector<double>> t = {{1, 20}, {15, 30}};
  EXPECT_EQ(fc::assign_pairs(t, fc::AssignObjective::kTotal), (std::vector<int>{0, 1}));
  EXPECT_EQ(fc::assign_pairs(t, fc::AssignObjective::kWorst), (std::vector<int>{1, 0}));
  // Three fires, two pairs, one fire nobody reaches: as many assigned as possible.
  const std::vector<std::vector<double>> u = {{kInf, kInf}, {5, 6}, {7, kInf}};
  EXPECT_EQ(fc::assign_pairs(u, fc::AssignObjective::kTotal), (std::vector<int>{-1, 1, 0}));
}

class FleetPlant : public ::testing::Test {
 protected:
  void SetUp() override {
    fc::MissionPlannerConfig cf = fc::test::config();
    fleet = std::make_unique<fc::FleetPlanner>(pairs(2), cf, fc::FleetParams{});
    fleet->set_map(plant_map());
    fleet->set_pose(0, true, {20.0, 10.0, deg(90)});
    fleet->set_pose(0, false, {20.0, 4.0, deg(90)});
    fleet->set_pose(1, true, {110.0, 10.0, deg(90)});
    fleet->set_pose(1, false, {110.0, 4.0, deg(90)});
  }
  std::unique_ptr<fc::FleetPlanner> fleet;
};

TEST_F(FleetPlant, TwoMissionsAssignedEachAvoidingTheOthersHose) {
  const std::vector<fc::MissionRequest> rq = {
      target_mission("west", {60.0, 80.0, deg(90)}, {35.0, 10.0}),
      target_mission("east", {140.0, 80.0, deg(90)}, {120.0, 12.0})};
  const fc::FleetPlanner::Assignment a = fleet->assign(rq, {0, 1});
  ASSERT_EQ(a.pair_of.size(), 2u);
  for (int k = 0; k < 2; ++k)
    ASSERT_GE(a.pair_of[k], 0) << "mission " << k << " unassigned: " << a.why[k];
  EXPECT_NE(a.pair_of[0], a.pair_of[1]);
  EXPECT_EQ(a.pair_of[0], 0);  // the nearer pair for each target
  EXPECT_EQ(a.pair_of[1], 1);
  const fc::ActiveMission& m0 = *fleet->active(0);
  const fc::ActiveMission& m1 = *fleet->active(1);
  EXPECT_EQ(m0.revision, 1u);
  EXPECT_GT(clearance_to_hose(m0, m1.laid_hose), 0.0);
  EXPECT_GT(clearance_to_hose(m1, m0.laid_hose), 0.0);
}

TEST_F(FleetPlant, BlockedRouteIsReplannedAndTheOtherMissionKeptBitForBit) {
  const std::vector<fc::MissionRequest> rq = {
      target_mission("west", {60.0, 80.0, deg(90)}, {35.0, 10.0}),
      target_mission("east", {140.0, 80.0, deg(90)}, {120.0, 12.0})};
  const fc::FleetPlanner::Assignment a = fleet->assign(rq, {0, 1});
  ASSERT_GE(a.pair_of[0], 0) << a.why[0];
  ASSERT_GE(a.pair_of[1], 0) << a.why[1];
  const fc::ActiveMission before0 = *fleet->active(0);
  const fc::ActiveMission before1 = *fleet->active(1);
  // Block the west shooter's route at its middle (a 6 m square on a free part of it).
  const Pose2D mid = before0.shooter[before0.shooter.size() / 2];
  const GridMap& g = plant_map()->grid;
  std::vector<std::uint8_t> cells = g.cells();
  for (int j = g.cell_y(mid.y - 3); j <= g.cell_y(mid.y + 3); ++j)
    for (int i = g.cell_x(mid.x - 3); i <= g.cell_x(mid.x + 3); ++i) cells[g.index(i, j)] = 1;
  std::string err;
  auto blocked =
      GridMap::create(g.width(), g.height(), g.resolution(), g.origin(), std::move(cells), &err);
  ASSERT_TRUE(blocked) << err;
  auto ctx = std::make_shared<const MapContext>(std::move(*blocked));
  fleet->set_map(ctx);
  const auto replans = fleet->recheck("map update");
  ASSERT_EQ(replans.size(), 1u);
  EXPECT_EQ(replans[0].pair, 0u);
  EXPECT_TRUE(replans[0].replanned) << replans[0].plan.reason;
  EXPECT_NE(replans[0].reason.find("the shooter's route blocked"), std::string::npos)
      << replans[0].reason;
  const fc::ActiveMission& after0 = *fleet->active(0);
  EXPECT_EQ(after0.revision, 2u);
  // The new route keeps out of the block (footprints recomputed here).
  for (const Pose2D& q : after0.shooter)
    for (double x = mid.x - 3; x <= mid.x + 3; x += 0.5)
      for (double y = mid.y - 3; y <= mid.y + 3; y += 0.5)
        EXPECT_GT(footprint_distance(ffrs::Footprint{}, q, {x, y}), 0.0);
  // The east mission is unchanged, bit for bit, still revision 1.
  const fc::ActiveMission& after1 = *fleet->active(1);
  EXPECT_EQ(after1.revision, 1u);
  ASSERT_EQ(after1.shooter.size(), before1.shooter.size());
  for (std::size_t i = 0; i < after1.shooter.size(); ++i) {
    EXPECT_EQ(after1.shooter[i].x, before1.shooter[i].x);
    EXPECT_EQ(after1.shooter[i].y, before1.shooter[i].y);
  }
  // A second check finds nothing to do.
  EXPECT_TRUE(fleet->recheck("map update").empty());
}

TEST_F(FleetPlant, RobotLeavingItsRouteIsDetectedOnce) {
  ASSERT_GE(
      fleet->assign({target_mission("west", {60.0, 80.0, deg(90)}, {35.0, 10.0})}, {0}).pair_of[0],
      0);
  const fc::ActiveMission& m = *fleet->active(0);
  const Pose2D on = m.shooter[m.shooter.size() / 3];
  EXPECT_FALSE(fleet->set_pose(0, true, on));
  EXPECT_NEAR(fleet->track(0, true).progress.deviation, 0.0, 1e-9);
  EXPECT_GT(fleet->track(0, true).progress.s, 1.0);
  EXPECT_TRUE(fleet->set_pose(0, true, {on.x + 4.0, on.y, on.yaw}));
  EXPECT_FALSE(fleet->set_pose(0, true, {on.x + 4.5, on.y, on.yaw}));  // reported once
}

TEST_F(FleetPlant, MissionThatMustCrossAnotherPairsHoseIsRejectedNamingIt) {
  // Pair 1's hose lies right across the plant south of the tank farms (y = 30 m, from wall to
  // wall): pair 2 in the staging yard cannot go north without crossing it.
  fc::ActiveMission wall;
  wall.mission_id = "wall";
  for (double x = 1.5; x <= 298.5; x += 0.5) wall.laid_hose.push_back({x, 30.0, 0.0});
  wall.shooter = {{150.0, 34.0, 0.0}, {150.5, 34.0, 0.0}};  // parked north of its hose
  fleet->set_active(0, wall);
  fc::MissionRequest rq = target_mission("north", {140.0, 80.0, deg(90)}, {120.0, 12.0});
  rq.shooter_pose = {110.0, 10.0, deg(90)};
  rq.hose_pose = {110.0, 4.0, deg(90)};
  const fc::MissionPlan plan = fleet->plan(1, rq);
  EXPECT_EQ(plan.state, fc::MissionState::kRejected);
  EXPECT_EQ(plan.rejection, fc::Rejection::kBlockedByHose) << plan.reason;
  EXPECT_NE(plan.reason.find("pair pair1 (mission wall)"), std::string::npos) << plan.reason;
  // The same mission south of the hose plans (the hose blocks only what crosses it).
  rq.target = {150.0, 18.0, 0.0};
  rq.water_source = {120.0, 12.0};
  const fc::MissionPlan south = fleet->plan(1, rq);
  EXPECT_EQ(south.state, fc::MissionState::kPlanned) << south.reason;
  // Pair 1 itself is not blocked by its own hose: its hose robot lays it.
  const auto blocked0 = fleet->blocked_map(0);
  EXPECT_FALSE(blocked0->grid.blocked(blocked0->grid.cell_x(100.0), blocked0->grid.cell_y(30.0)));
  const auto blocked1 = fleet->blocked_map(1);
  EXPECT_TRUE(blocked1->grid.blocked(blocked1->grid.cell_x(100.0), blocked1->grid.cell_y(30.0)));
}

TEST_F(FleetPlant, AFailedMissionsHoseStaysAnObstacleUntilThePairsNextMission) {
  fc::ActiveMission wall;
  wall.mission_id = "wall";
  for (double x = 1.5; x <= 298.5; x += 0.5) wall.laid_hose.push_back({x, 30.0, 0.0});
  wall.shooter = {{150.0, 34.0, 0.0}, {150.5, 34.0, 0.0}};
  auto hose_blocked_for_pair1 = [&] {
    const auto m = fleet->blocked_map(1);
    return m->grid.blocked(m->grid.cell_x(100.0), m->grid.cell_y(30.0));
  };
  fleet->set_active(0, wall);
  ASSERT_TRUE(hose_blocked_for_pair1());
  // Its replan failed while under way: the pair is free, its hose still lies there.
  fleet->clear_active(0, /*keep_obstacles=*/true);
  EXPECT_FALSE(fleet->active(0).has_value());
  EXPECT_TRUE(hose_blocked_for_pair1());
  // The pair's next mission replaces it.
  fc::ActiveMission next;
  next.mission_id = "next";
  next.shooter = {{20.0, 10.0, 0.0}, {20.5, 10.0, 0.0}};
  fleet->set_active(0, next);
  EXPECT_FALSE(hose_blocked_for_pair1());
  // A superseded mission frees its hose at once.
  fleet->set_active(0, wall);
  fleet->clear_active(0);
  EXPECT_FALSE(hose_blocked_for_pair1());
}

TEST_F(FleetPlant, ReplanToTheSameRoutesIsNoNewRevision) {
  ASSERT_GE(
      fleet->assign({target_mission("west", {60.0, 80.0, deg(90)}, {35.0, 10.0})}, {0}).pair_of[0],
      0);
  const fc::ActiveMission before = *fleet->active(0);
  // The robots still at their starts, nothing changed: planning again gives the same routes.
  const fc::FleetPlanner::Replan r = fleet->replan(0, "test");
  ASSERT_EQ(r.plan.state, fc::MissionState::kPlanned) << r.plan.reason;
  EXPECT_TRUE(r.unchanged);
  EXPECT_FALSE(r.replanned);
  EXPECT_EQ(fleet->active(0)->revision, 1u);
  EXPECT_EQ(fleet->active(0)->shooter.size(), before.shooter.size());
}

TEST_F(FleetPlant, NewZoneOnARouteIsReplannedAroundAndTheReasonSaysSo) {
  ASSERT_GE(
      fleet->assign({target_mission("west", {60.0, 80.0, deg(90)}, {35.0, 10.0})}, {0}).pair_of[0],
      0);
  const fc::ActiveMission before = *fleet->active(0);
  const Pose2D mid = before.shooter[before.shooter.size() / 2];
  ffrs::Zone z;
  z.id = "gas";
  z.center = {mid.x, mid.y};
  z.radius = 3.0;
  std::string err;
  ASSERT_TRUE(fleet->set_zones({z}, &err)) << err;
  const auto rs = fleet->recheck("hazard zones changed");
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_TRUE(rs[0].replanned) << rs[0].plan.reason;
  EXPECT_EQ(rs[0].reason.rfind("hazard zones changed: the shooter's route blocked at", 0), 0u)
      << rs[0].reason;
  const fc::ActiveMission& after = *fleet->active(0);
  EXPECT_EQ(after.revision, 2u);
  EXPECT_EQ(after.revision_reason, rs[0].reason);
  for (const Path* p : {&after.shooter, &after.hose, &after.rollback})
    for (const Pose2D& q : *p)
      EXPECT_GT(footprint_distance(ffrs::Footprint{}, q, z.center), z.radius - 1e-9);
}
