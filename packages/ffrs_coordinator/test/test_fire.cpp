// Fire missions: the radiant heat model, the checks of fires and parameters, and the choice of
// the shooting pose on small synthetic maps (a burning tank in a yard, walls around it, wind,
// hazard zones), each rule re-checked here from the plan; the chosen pose against brute force.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ffrs_coordinator/geometry.hpp"
#include "ffrs_coordinator/mission_planner.hpp"
#include "ffrs_core/dubins.hpp"
#include "test_maps.hpp"

namespace fc = ffrs::coordinator;
using ffrs::GridMap;
using ffrs::kPi;
using ffrs::MapContext;
using ffrs::Point2;
using ffrs::Pose2D;

namespace {

/// A 160 m x 120 m yard (1 m cells); `blocked(x, y)` marks cells by their centre.
template <class F>
std::shared_ptr<const MapContext> yard(F&& blocked) {
  const int w = 160, h = 120;
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(w) * h, 0);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      cells[static_cast<std::size_t>(j) * w + i] = blocked(i + 0.5, j + 0.5);
  std::string err;
  auto g = GridMap::create(w, h, 1.0, {0, 0}, std::move(cells), &err);
  EXPECT_TRUE(g) << err;
  return std::make_shared<const MapContext>(std::move(*g));
}

bool in_disc(double x, double y, double cx, double cy, double r) {
  return std::hypot(x - cx, y - cy) <= r;
}

// A burning tank of radius 6 m at (110, 60).
constexpr double kFx = 110.0, kFy = 60.0, kFr = 6.0;
bool tank(double x, double y) { return in_disc(x, y, kFx, kFy, kFr); }

fc::MissionRequest fire_mission(double wind_dir = 0.0, double wind_speed = 0.0) {
  fc::MissionRequest r;
  r.mission_id = "fire";
  r.shooter_pose = {20.0, 60.0, 0.0};
  r.hose_pose = {12.0, 60.0, 0.0};
  r.water_source = {14.0, 52.0};
  fc::Fire f;
  f.center = {kFx, kFy};
  f.radius = kFr;
  f.heat_release_rate = 40000.0;  // [kW]
  f.wind_direction = wind_dir;
  f.wind_speed = wind_speed;
  r.fire = f;
  return r;
}

double rect_distance(const fc::OrientedRect& r, Point2 p) {
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  const double dx = p.x - r.center.x, dy = p.y - r.center.y;
  const double u = std::abs(c * dx + s * dy) - r.half_length;
  const double v = std::abs(-s * dx + c * dy) - r.half_width;
  return std::hypot(std::max(u, 0.0), std::max(v, 0.0));
}

// Every fire rule, recomputed here from the plan (see fire.hpp).
void expect_fire_rules(const fc::MissionPlannerConfig& cf, const GridMap& map,
                       const fc::MissionRequest& req, const fc::MissionPlan& p) {
  ASSERT_EQ(p.state, fc::MissionState::kPlanned) << p.reason;
  ASSERT_TRUE(p.fire);
  const fc::FireReport& fr = *p.fire;
  const fc::Fire& f = *req.fire;
  const fc::FireParams& fp = cf.fire;
  ASSERT_GE(fr.chosen, 0);
  const Pose2D pose = fr.candidates[static_cast<std::size_t>(fr.chosen)].pose;
  const Pose2D end = p.shooter_route.back();
  EXPECT_NEAR(end.x, pose.x, 1e-9);
  EXPECT_NEAR(end.y, pose.y, 1e-9);
  EXPECT_NEAR(end.yaw, pose.yaw, 1e-9);
  const Point2 cannon{pose.x + fp.cannon_offset * std::cos(pose.yaw),
                      pose.y + fp.cannon_offset * std::sin(pose.yaw)};
  const double edge = std::hypot(cannon.x - f.center.x, cannon.y - f.center.y) - f.radius;
  EXPECT_GE(edge, fp.range_min - 1e-9);
  EXPECT_LE(edge, fp.range_max + 1e-9);
  const double bearing = std::atan2(f.center.y - cannon.y, f.center.x - cannon.x);
  EXPECT_LE(std::abs(std::remainder(bearing - pose.yaw, 2 * kPi)), fp.yaw_range + 1e-9);
  const double d = rect_distance(fc::footprint_rect(cf.shooter_robot.footprint, pose), f.center);
  const double q = fp.radiant_fraction * f.heat_release_rate / (4 * kPi * d * d);
  EXPECT_LE(q, fp.robot_heat_limit);
  if (f.wind_speed >= fp.wind_min_speed) {
    const double ux = cannon.x - f.center.x, uy = cannon.y - f.center.y;
    const double a = std::acos((ux * std::cos(f.wind_direction) + uy * std::sin(f.wind_direction)) /
                               std::hypot(ux, uy));
    EXPECT_GT(a, fp.downwind_half_angle);
  }
  // Line of sight sampled every 0.05 m up to los_margin before the edge.
  const double len = std::hypot(f.center.x - cannon.x, f.center.y - cannon.y);
  for (double s = 0; s <= len - f.radius - fp.los_margin; s += 0.05) {
    const double x = cannon.x + (f.center.x - cannon.x) / len * s;
    const double y = cannon.y + (f.center.y - cannon.y) / len * s;
    ASSERT_FALSE(map.blocked(map.cell_x(x), map.cell_y(y)))
        << "line of sight at " << x << ", " << y;
  }
  // Both robots' routes out of the robots' heat zone, the hose out of the hose's.
  for (const ffrs::Path* route : {&p.shooter_route, &p.hose_route, &p.rollback_route})
    for (const Pose2D& r : *route)
      EXPECT_GE(rect_distance(fc::footprint_rect(cf.hose_robot.footprint, r), f.center),
                fr.robot_zone_radius - 1e-9);
  for (const Pose2D& h : p.laid_hose.points)
    EXPECT_GE(std::hypot(h.x - f.center.x, h.y - f.center.y), fr.hose_zone_radius - 1e-9);
  EXPECT_LE(p.hose_used, 300.0 + 1e-9);
  int total = 0;
  for (int c : fr.counts) total += c;
  EXPECT_EQ(total, static_cast<int>(fr.candidates.size()));
  EXPECT_EQ(fr.counts[static_cast<std::size_t>(fc::CandidateVerdict::kChosen)], 1);
  EXPECT_NE(fr.summary.find("water flows after"), std::string::npos) << fr.summary;
}

}  // namespace

TEST(FireModel, PointSourceFluxAndZones) {
  fc::FireParams p;
  fc::Fire f;
  f.radius = 5.0;
  EXPECT_NEAR(fc::heat_release_rate(f, p), 1000.0 * kPi * 25.0, 1e-9);  // from the area
  f.heat_release_rate = 40000.0;
  EXPECT_DOUBLE_EQ(fc::heat_release_rate(f, p), 40000.0);
  // chi_r Q / (4 pi d^2) = 0.3 * 40000 / (4 pi 100) at 10 m.
  EXPECT_NEAR(fc::radiant_flux(f, p, 10.0), 12000.0 / (400.0 * kPi), 1e-9);
  const double r = fc::heat_zone_radius(f, p, 12.5);
  EXPECT_NEAR(r, std::sqrt(12000.0 / (4 * kPi * 12.5)), 1e-9);
  EXPECT_NEAR(fc::radiant_flux(f, p, r), 12.5, 1e-9);
  f.heat_release_rate = 1.0;  // a tiny fire: the zone is at least the burning area
  EXPECT_DOUBLE_EQ(fc::heat_zone_radius(f, p, 12.5), 5.0);
}

TEST(FireModel, BadFiresAndParametersAreNamed) {
  std::string why;
  fc::Fire f;
  f.radius = -1;
  EXPECT_FALSE(fc::validate(f, &why));
  EXPECT_NE(why.find("radius"), std::string::npos);
  f = {};
  f.center.x = std::nan("");
  EXPECT_FALSE(fc::validate(f, &why));
  EXPECT_NE(why.find("position"), std::string::npos);
  f = {};
  f.heat_release_rate = -5;
  EXPECT_FALSE(fc::validate(f, &why));
  EXPECT_NE(why.find("heat release rate"), std::string::npos);
  f = {};
  f.wind_speed = -1;
  EXPECT_FALSE(fc::validate(f, &why));
  EXPECT_NE(why.find("wind speed"), std::string::npos);
  EXPECT_TRUE(fc::validate(fc::Fire{}, &why));
  fc::FireParams p;
  p.range_max = p.range_min;
  EXPECT_FALSE(fc::validate(p, &why));
  EXPECT_NE(why.find("range"), std::string::npos);
  p = {};
  p.bound_scale = 0.5;
  EXPECT_FALSE(fc::validate(p, &why));
  EXPECT_NE(why.find("bound_scale"), std::string::npos);
  p = {};
  p.heading_offsets.clear();
  EXPECT_FALSE(fc::validate(p, &why));
  EXPECT_TRUE(fc::validate(fc::FireParams{}, &why));
}

TEST(FireMission, ChoosesAPoseThatMeetsEveryRule) {
  auto map = yard(tank);
  fc::MissionPlannerConfig cf = fc::test::config();
  fc::MissionPlanner mp(map, cf);
  const fc::MissionRequest req = fire_mission();
  const fc::MissionPlan p = mp.plan(req);
  expect_fire_rules(cf, map->grid, req, p);
  // The same request again: the same pose (deterministic, cached heat-zone planner).
  const fc::MissionPlan again = mp.plan(req);
  ASSERT_EQ(again.state, fc::MissionState::kPlanned);
  EXPECT_EQ(again.fire->chosen, p.fire->chosen);
  EXPECT_DOUBLE_EQ(again.fire->objective, p.fire->objective);
}

TEST(FireMission, WindKeepsTheCannonOutOfTheDownwindSector) {
  auto map = yard(tank);
  fc::MissionPlannerConfig cf = fc::test::config();
  fc::MissionPlanner mp(map, cf);
  const fc::MissionPlan calm = mp.plan(fire_mission());
  ASSERT_EQ(calm.state, fc::MissionState::kPlanned) << calm.reason;
  // Without wind the robots come from the west and shoot from there; a wind blowing west puts
  // that side downwind.
  const Point2 c0 = calm.fire->cannon;
  ASSERT_LT(c0.x, kFx);
  const fc::MissionRequest windy = fire_mission(kPi, 5.0);
  const fc::MissionPlan p = mp.plan(windy);
  expect_fire_rules(cf, map->grid, windy, p);
  EXPECT_GT(p.fire->counts[static_cast<std::size_t>(fc::CandidateVerdict::kDownwind)], 0);
  EXPECT_TRUE(p.fire->wind_applies);
  // Below wind_min_speed the rule does not apply.
  const fc::MissionPlan light = mp.plan(fire_mission(kPi, 0.5));
  ASSERT_EQ(light.state, fc::MissionState::kPlanned);
  EXPECT_EQ(light.fire->counts[static_cast<std::size_t>(fc::CandidateVerdict::kDownwind)], 0);
}

TEST(FireMission, LineOfSightThroughTheOnlyGapInAWall) {
  // A square wall 25 m around the tank with a 14 m gap on its west side.
  auto walled = [](double x, double y) {
    if (tank(x, y)) return true;
    const double dx = std::abs(x - kFx), dy = std::abs(y - kFy);
    const bool ring = std::max(dx, dy) >= 25.0 && std::max(dx, dy) < 27.0;
    const bool gap = x < kFx && dy < 7.0;
    return ring && !gap;
  };
  auto map = yard(walled);
  fc::MissionPlannerConfig cf = fc::test::config();
  fc::MissionPlanner mp(map, cf);
  const fc::MissionRequest req = fire_mission();
  const fc::MissionPlan p = mp.plan(req);
  expect_fire_rules(cf, map->grid, req, p);
  EXPECT_GT(p.fire->counts[static_cast<std::size_t>(fc::CandidateVerdict::kLineOfSight)], 0);
  // Walled in completely: no pose sees the fire, the rejection counts the reasons.
  auto closed = [&](double x, double y) {
    const double dx = std::abs(x - kFx), dy = std::abs(y - kFy);
    return tank(x, y) || (std::max(dx, dy) >= 25.0 && std::max(dx, dy) < 27.0);
  };
  auto map2 = yard(closed);
  fc::MissionPlanner mp2(map2, cf);
  const fc::MissionPlan none = mp2.plan(req);
  EXPECT_EQ(none.state, fc::MissionState::kRejected);
  EXPECT_EQ(none.rejection, fc::Rejection::kNoShootingPose);
  EXPECT_NE(none.reason.find("line_of_sight"), std::string::npos) << none.reason;
  ASSERT_TRUE(none.fire);
  EXPECT_EQ(none.fire->chosen, -1);
}

TEST(FireMission, RobotsStandingInTheHeatZoneAreRejected) {
  auto map = yard(tank);
  fc::MissionPlanner mp(map, fc::test::config());
  fc::MissionRequest req = fire_mission();
  req.shooter_pose = {kFx - 12.0, kFy, 0.0};  // 40 MW: the robots' zone reaches about 8.7 m
  req.fire->heat_release_rate = 200000.0;     // 200 MW: about 19.5 m
  const fc::MissionPlan p = mp.plan(req);
  EXPECT_EQ(p.state, fc::MissionState::kRejected);
  EXPECT_NE(p.reason.find("stands in the heat zone"), std::string::npos) << p.reason;
}

TEST(FireMission, BadFireAndFireOutsideTheMapAreInvalidRequests) {
  auto map = yard(tank);
  fc::MissionPlanner mp(map, fc::test::config());
  fc::MissionRequest req = fire_mission();
  req.fire->radius = std::nan("");
  fc::MissionPlan p = mp.plan(req);
  EXPECT_EQ(p.rejection, fc::Rejection::kInvalidRequest);
  EXPECT_NE(p.reason.find("radius"), std::string::npos) << p.reason;
  req = fire_mission();
  req.fire->center = {500.0, 60.0};
  p = mp.plan(req);
  EXPECT_EQ(p.rejection, fc::Rejection::kInvalidRequest);
  EXPECT_NE(p.reason.find("outside the map"), std::string::npos) << p.reason;
  req = fire_mission();
  p = mp.plan(req, [] { return true; });
  EXPECT_EQ(p.rejection, fc::Rejection::kCancelled);
}

TEST(FireMission, HazardZonesKeepEveryRouteOut) {
  auto map = yard(tank);
  ffrs::Zone z;
  z.id = "gas";
  z.center = {60.0, 60.0};  // on the straight way from the yard to the fire
  z.radius = 10.0;
  fc::MissionPlannerConfig cf = fc::test::config();
  fc::MissionPlanner mp(map, cf, {z});
  ASSERT_TRUE(mp.config_error().empty()) << mp.config_error();
  const fc::MissionRequest req = fire_mission();
  const fc::MissionPlan p = mp.plan(req);
  expect_fire_rules(cf, map->grid, req, p);
  for (const ffrs::Path* route : {&p.shooter_route, &p.hose_route, &p.rollback_route})
    for (const Pose2D& r : *route)
      EXPECT_GE(rect_distance(fc::footprint_rect(cf.shooter_robot.footprint, r), z.center),
                z.radius);
  for (const Pose2D& h : p.laid_hose.points)
    EXPECT_GE(std::hypot(h.x - z.center.x, h.y - z.center.y), z.radius);
}

// A water source a few metres ahead of a shooting pose costs the hose a loop: it leaves the
// coupling within 90 deg of straight back and bends no tighter than 5 m. The pose's estimate
// grows by that loop (the shortest such curve, recomputed here from Dubins paths sampled every
// 0.5 deg of start and 2 deg of end heading, less the straight line), while a source as far
// straight behind it adds nothing; everything else in the two estimates is the same.
TEST(FireMission, ASourceAheadOfThePoseCostsTheHoseALoop) {
  auto map = yard(tank);
  fc::MissionPlannerConfig cf = fc::test::config();
  cf.fire.max_full_plans = 1;
  fc::MissionPlanner mp(map, cf);
  // The candidate due west of the tank on the first ring, facing it: cannon 10 m from the edge.
  const double edge_x = kFx - kFr - cf.fire.range_min;
  const Pose2D pose{edge_x - cf.fire.cannon_offset, kFy, 0.0};
  const Point2 coupling{pose.x - cf.shooter_robot.footprint.rear_overhang, kFy};
  const double d = 8.0;  // [m] source to coupling
  auto bound_with_source = [&](double x) {
    fc::MissionRequest req = fire_mission();
    req.fire->heat_release_rate = 3000.0;  // zones no larger than the tank
    req.water_source = {x, kFy};
    const fc::MissionPlan p = mp.plan(req);
    EXPECT_TRUE(p.fire) << p.reason;
    if (!p.fire) return 0.0;
    for (const fc::FireCandidate& c : p.fire->candidates)
      if (std::hypot(c.pose.x - pose.x, c.pose.y - pose.y) < 1e-6 &&
          std::abs(std::remainder(c.pose.yaw - pose.yaw, 2 * kPi)) < 1e-6) {
        EXPECT_GT(c.bound, 0.0) << "verdict " << fc::to_string(c.verdict);
        return c.bound;
      }
    ADD_FAILURE() << "no candidate at the pose";
    return 0.0;
  };
  const double ahead = bound_with_source(coupling.x + d);
  const double behind = bound_with_source(coupling.x - d);
  const double r = 1.0 / cf.hose.kappa_max;
  double curve = std::numeric_limits<double>::infinity();
  for (double a = -90.0; a <= 90.0; a += 0.5)
    for (double e = 0.0; e < 360.0; e += 2.0)
      curve = std::min(curve, ffrs::dubins_distance({coupling.x, coupling.y, kPi + a * kPi / 180},
                                                    {coupling.x + d, kFy, e * kPi / 180}, r));
  const double loop = (curve - d) / fire_mission().hose_speed;
  EXPECT_GT(loop, 10.0);
  EXPECT_GE(ahead - behind, loop - 1e-6);  // sampled every 15 deg: never below the least
  EXPECT_LE(ahead - behind, loop + 0.5);
}

TEST(FireMission, ChosenPoseWithinFivePercentOfBruteForce) {
  // Obstacles around the tank: a pipe rack north-west, a block south, a smaller tank east.
  auto site = [](double x, double y) {
    return tank(x, y) || (x > 70 && x < 95 && y > 78 && y < 81) ||
           (x > 95 && x < 125 && y > 25 && y < 38) || in_disc(x, y, 140, 70, 5) ||
           (x > 40 && x < 44 && y > 30 && y < 90);
  };
  auto map = yard(site);
  fc::MissionPlannerConfig cf = fc::test::config();
  cf.fire.bearing_step = 20.0 * kPi / 180.0;  // the same candidates for both, half the default
  fc::MissionPlanner mp(map, cf);
  fc::MissionPlannerConfig brute_cf = cf;
  brute_cf.fire.exhaustive = true;
  brute_cf.mission_time_budget = 600.0;
  fc::MissionPlanner brute(map, brute_cf);
  for (double wind : {-1.0, kPi / 2}) {
    SCOPED_TRACE(wind);
    const fc::MissionRequest req = wind < 0 ? fire_mission() : fire_mission(wind, 4.0);
    const fc::MissionPlan p = mp.plan(req);
    const fc::MissionPlan b = brute.plan(req);
    expect_fire_rules(cf, map->grid, req, p);
    ASSERT_EQ(b.state, fc::MissionState::kPlanned) << b.reason;
    EXPECT_LE(p.fire->objective, 1.05 * b.fire->objective)
        << "chosen " << p.fire->objective << " s, brute force " << b.fire->objective << " s";
    EXPECT_GE(p.fire->objective, b.fire->objective - 1e-9);  // brute force is the best
    EXPECT_GT(b.fire->full_plans, p.fire->full_plans);
  }
}
