#include <gtest/gtest.h>

#include <cmath>

#include "ffrs_bridge/markers.hpp"

using namespace ffrs::bridge;

namespace {

const MarkerSpec* find(const std::vector<MarkerSpec>& ms, const std::string& ns, int32_t id) {
  for (const auto& m : ms)
    if (m.ns == ns && m.id == id && m.action == kAdd) return &m;
  return nullptr;
}

std::vector<Pose2> straight(double length, double spacing, double y) {
  std::vector<Pose2> out;
  for (double x = 0; x <= length + 1e-9; x += spacing) out.push_back({x, y, 0});
  return out;
}

}  // namespace

TEST(Markers, EmptySceneOnlyClears) {
  const auto ms = scene_markers(Scene{}, MarkerStyle{});
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].action, kDeleteAll);
}

TEST(Markers, ZonesAreClosedOutlines) {
  Scene sc;
  ZoneShape c;
  c.id = "gas";
  c.center = {10, 20, 0};
  c.radius = 4;
  ZoneShape p;
  p.id = "collapse";
  p.circle = false;
  p.polygon = {{0, 0, 0}, {5, 0, 0}, {5, 5, 0}};
  sc.zones = {c, p};
  MarkerStyle st;
  const auto ms = scene_markers(sc, st);
  ASSERT_EQ(ms.front().action, kDeleteAll);
  const MarkerSpec* mc = find(ms, kNsZones, 0);
  ASSERT_TRUE(mc);
  EXPECT_EQ(mc->type, kLineStrip);
  EXPECT_EQ(mc->text, "gas");
  ASSERT_EQ(mc->points.size(), static_cast<std::size_t>(st.circle_segments + 1));
  for (const P3& q : mc->points) {
    EXPECT_NEAR(std::hypot(q.x - 10, q.y - 20), 4.0, 1e-9);
    EXPECT_DOUBLE_EQ(q.z, st.z);
  }
  const MarkerSpec* mp = find(ms, kNsZones, 1);
  ASSERT_TRUE(mp);
  ASSERT_EQ(mp->points.size(), 4u);
  EXPECT_DOUBLE_EQ(mp->points.back().x, 0);
  EXPECT_DOUBLE_EQ(mp->points[2].y, 5);
}

TEST(Markers, FireHeatZonesAndShootingPose) {
  Scene sc;
  sc.fire = FireShape{{50, 40, 0}, 6, 20, 30};
  sc.shooting_pose = Pose2{30, 40, M_PI / 2};
  sc.mission_id = "m1";
  const auto ms = scene_markers(sc, MarkerStyle{});
  const MarkerSpec* f = find(ms, kNsFire, 0);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->type, kCylinder);
  EXPECT_DOUBLE_EQ(f->position.x, 50);
  EXPECT_DOUBLE_EQ(f->position.y, 40);
  EXPECT_DOUBLE_EQ(f->scale.x, 12);
  EXPECT_DOUBLE_EQ(f->scale.y, 12);
  const MarkerSpec* robot_zone = find(ms, kNsFire, 1);
  const MarkerSpec* hose_zone = find(ms, kNsFire, 2);
  ASSERT_TRUE(robot_zone && hose_zone);
  EXPECT_NEAR(std::hypot(robot_zone->points[3].x - 50, robot_zone->points[3].y - 40), 20, 1e-9);
  EXPECT_NEAR(std::hypot(hose_zone->points[7].x - 50, hose_zone->points[7].y - 40), 30, 1e-9);
  const MarkerSpec* a = find(ms, kNsShootingPose, 0);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->type, kArrow);
  EXPECT_DOUBLE_EQ(a->position.x, 30);
  EXPECT_NEAR(2 * std::atan2(a->orientation[2], a->orientation[3]), M_PI / 2, 1e-12);
  // Without heat radii no heat circles.
  sc.fire->robot_zone_radius = sc.fire->hose_zone_radius = 0;
  const auto ms2 = scene_markers(sc, MarkerStyle{});
  EXPECT_FALSE(find(ms2, kNsFire, 1));
  EXPECT_FALSE(find(ms2, kNsFire, 2));
}

TEST(Markers, RoutesWithFootprintsEveryStep) {
  Scene sc;
  sc.shooter_route = straight(20, 1, 10);  // 21 poses, x 0..20
  MarkerStyle st;
  st.footprint = {3.0, 2.0, 0.5};
  st.footprint_step = 5.0;
  const auto ms = scene_markers(sc, st);
  const MarkerSpec* r = find(ms, kNsRoutes, kRouteShooter);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->points.size(), 21u);
  EXPECT_DOUBLE_EQ(r->points[20].x, 20);
  EXPECT_FALSE(find(ms, kNsRoutes, kRoutePlan));
  const MarkerSpec* f = find(ms, kNsFootprints, kRouteShooter);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->type, kLineList);
  // Footprints at x = 0, 5, 10, 15, 20: four edges (8 points) each.
  ASSERT_EQ(f->points.size(), 5u * 8u);
  // First rectangle about the rear axle at (0, 10): x -0.5..2.5, y 9..11.
  EXPECT_DOUBLE_EQ(f->points[0].x, -0.5);
  EXPECT_DOUBLE_EQ(f->points[0].y, 9.0);
  EXPECT_DOUBLE_EQ(f->points[1].x, 2.5);
  EXPECT_DOUBLE_EQ(f->points[3].y, 11.0);
  // The last at x = 20.
  EXPECT_DOUBLE_EQ(f->points[8 * 4].x, 19.5);
}

TEST(Markers, FootprintCornersRotate) {
  const auto k = footprint_corners({1, 2, M_PI / 2}, {4.0, 2.0, 1.0}, 0.3);
  ASSERT_EQ(k.size(), 4u);
  // Rear right: 1 m behind (down -y), 1 m right (+x).
  EXPECT_NEAR(k[0].x, 2.0, 1e-12);
  EXPECT_NEAR(k[0].y, 1.0, 1e-12);
  // Front left: 3 m ahead (+y), 1 m left (-x).
  EXPECT_NEAR(k[2].x, 0.0, 1e-12);
  EXPECT_NEAR(k[2].y, 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(k[2].z, 0.3);
}

TEST(Markers, HoseAndRobots) {
  Scene sc;
  sc.laid_hose = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}};
  sc.hose_pose = Pose2{5, 5, 0};
  const auto ms = scene_markers(sc, MarkerStyle{});
  const MarkerSpec* h = find(ms, kNsHose, 0);
  ASSERT_TRUE(h);
  ASSERT_EQ(h->points.size(), 3u);
  EXPECT_DOUBLE_EQ(h->points[2].y, 10);
  EXPECT_FALSE(find(ms, kNsRobots, 0));
  const MarkerSpec* rb = find(ms, kNsRobots, 1);
  ASSERT_TRUE(rb);
  ASSERT_EQ(rb->points.size(), 5u);
  EXPECT_DOUBLE_EQ(rb->points.front().x, rb->points.back().x);
}
