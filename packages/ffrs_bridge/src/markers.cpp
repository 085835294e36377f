#include "ffrs_bridge/markers.hpp"

#include <cmath>

namespace ffrs::bridge {

namespace {

constexpr Rgba kZoneColor{0.9f, 0.1f, 0.1f, 0.9f};
constexpr Rgba kFireColor{1.0f, 0.35f, 0.0f, 0.8f};
constexpr Rgba kRobotHeatColor{1.0f, 0.55f, 0.0f, 0.9f};
constexpr Rgba kHoseHeatColor{1.0f, 0.85f, 0.1f, 0.9f};
constexpr Rgba kShootingColor{0.0f, 0.8f, 0.9f, 1.0f};
constexpr Rgba kHoseColor{0.75f, 0.2f, 0.1f, 1.0f};
constexpr Rgba kRouteColors[4] = {
    {0.6f, 0.3f, 0.9f, 1.0f},   // the planner's path
    {0.1f, 0.4f, 1.0f, 1.0f},   // shooter
    {0.1f, 0.75f, 0.2f, 1.0f},  // hose robot
    {0.8f, 0.8f, 0.2f, 1.0f},   // rollback
};

void set_yaw(double yaw, double q[4]) {
  q[0] = 0;
  q[1] = 0;
  q[2] = std::sin(0.5 * yaw);
  q[3] = std::cos(0.5 * yaw);
}

MarkerSpec line(const char* ns, int32_t id, int32_t type, const Rgba& color, double width) {
  MarkerSpec m;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.color = color;
  m.scale = {width, 0, 0};
  return m;
}

std::vector<P3> circle(const P3& c, double r, double z, int segments) {
  std::vector<P3> out;
  for (int i = 0; i <= segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    out.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a), z});
  }
  return out;
}

/// Poses every `step` metres of arc length along `path` (the first included) and the last.
std::vector<Pose2> every(const std::vector<Pose2>& path, double step) {
  std::vector<Pose2> out;
  if (path.empty()) return out;
  out.push_back(path.front());
  double since = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    since += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    if (since >= step) {
      out.push_back(path[i]);
      since = 0;
    }
  }
  const Pose2& last = path.back();
  if (out.size() == 1 || out.back().x != last.x || out.back().y != last.y ||
      out.back().yaw != last.yaw)
    out.push_back(last);
  return out;
}

}  // namespace

std::vector<P3> footprint_corners(const Pose2& pose, const FootprintSpec& fp, double z) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double rear = -fp.rear_overhang, front = fp.length - fp.rear_overhang;
  const double half = 0.5 * fp.width;
  const double body[4][2] = {{rear, -half}, {front, -half}, {front, half}, {rear, half}};
  std::vector<P3> out;
  for (const auto& b : body)
    out.push_back({pose.x + c * b[0] - s * b[1], pose.y + s * b[0] + c * b[1], z});
  return out;
}

std::vector<MarkerSpec> scene_markers(const Scene& scene, const MarkerStyle& style) {
  std::vector<MarkerSpec> out;
  MarkerSpec clear;
  clear.action = kDeleteAll;
  out.push_back(clear);
  const double z = style.z;

  for (std::size_t i = 0; i < scene.zones.size(); ++i) {
    const ZoneShape& zone = scene.zones[i];
    MarkerSpec m = line(kNsZones, static_cast<int32_t>(i), kLineStrip, kZoneColor, 0.4);
    if (zone.circle) {
      m.points = circle(zone.center, zone.radius, z, style.circle_segments);
    } else {
      for (const P3& v : zone.polygon) m.points.push_back({v.x, v.y, z});
      if (!m.points.empty()) m.points.push_back(m.points.front());
    }
    m.text = zone.id;
    if (m.points.size() >= 2) out.push_back(std::move(m));
  }

  if (scene.fire) {
    const FireShape& f = *scene.fire;
    MarkerSpec m;
    m.ns = kNsFire;
    m.id = 0;
    m.type = kCylinder;
    m.position = {f.center.x, f.center.y, 0.5};
    m.scale = {2 * f.radius, 2 * f.radius, 1.0};
    m.color = kFireColor;
    m.text = scene.mission_id;
    out.push_back(std::move(m));
    if (f.robot_zone_radius > 0) {
      MarkerSpec r = line(kNsFire, 1, kLineStrip, kRobotHeatColor, 0.3);
      r.points = circle(f.center, f.robot_zone_radius, z, style.circle_segments);
      out.push_back(std::move(r));
    }
    if (f.hose_zone_radius > 0) {
      MarkerSpec r = line(kNsFire, 2, kLineStrip, kHoseHeatColor, 0.3);
      r.points = circle(f.center, f.hose_zone_radius, z, style.circle_segments);
      out.push_back(std::move(r));
    }
  }

  if (scene.shooting_pose) {
    MarkerSpec m;
    m.ns = kNsShootingPose;
    m.id = 0;
    m.type = kArrow;
    m.position = {scene.shooting_pose->x, scene.shooting_pose->y, 2 * z};
    set_yaw(scene.shooting_pose->yaw, m.orientation);
    m.scale = {4.0, 0.6, 0.6};
    m.color = kShootingColor;
    m.text = scene.mission_id;
    out.push_back(std::move(m));
  }

  const std::vector<Pose2>* routes[4] = {&scene.plan, &scene.shooter_route, &scene.hose_route,
                                         &scene.rollback_route};
  for (int32_t id = 0; id < 4; ++id) {
    const auto& path = *routes[id];
    if (path.size() < 2) continue;
    MarkerSpec m = line(kNsRoutes, id, kLineStrip, kRouteColors[id], 0.25);
    for (const Pose2& p : path) m.points.push_back({p.x, p.y, z});
    out.push_back(std::move(m));
    MarkerSpec f = line(kNsFootprints, id, kLineList, kRouteColors[id], 0.08);
    Rgba c = kRouteColors[id];
    c.a = 0.6f;
    f.color = c;
    for (const Pose2& p : every(path, style.footprint_step)) {
      const auto k = footprint_corners(p, style.footprint, z);
      for (int e = 0; e < 4; ++e) {
        f.points.push_back(k[static_cast<std::size_t>(e)]);
        f.points.push_back(k[static_cast<std::size_t>((e + 1) % 4)]);
      }
    }
    out.push_back(std::move(f));
  }

  if (scene.laid_hose.size() >= 2) {
    MarkerSpec m = line(kNsHose, 0, kLineStrip, kHoseColor, 0.5);
    for (const P3& p : scene.laid_hose) m.points.push_back({p.x, p.y, 1.5 * z});
    out.push_back(std::move(m));
  }

  const std::optional<Pose2>* robots[2] = {&scene.shooter_pose, &scene.hose_pose};
  for (int32_t id = 0; id < 2; ++id) {
    if (!*robots[id]) continue;
    MarkerSpec m = line(kNsRobots, id, kLineStrip, kRouteColors[id + 1], 0.2);
    m.points = footprint_corners(**robots[id], style.footprint, 2 * z);
    m.points.push_back(m.points.front());
    m.text = id == 0 ? "shooter" : "hose";
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace ffrs::bridge
