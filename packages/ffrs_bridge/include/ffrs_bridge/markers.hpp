/**
 * @file markers.hpp
 * @brief What ffrs_bridge draws as visualization_msgs/MarkerArray: the planner's path and the
 *        mission routes with robot footprints along them, the laid hose, the fire with its heat
 *        zones, the chosen shooting pose, the hazard zones and the robots where they are. Free
 *        of DDS: a scene in, markers out (the bridge converts them to the DDS type).
 *
 * All coordinates are in the map frame [m]; headings [rad].
 */
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ffrs::bridge {

/// @brief visualization_msgs/Marker types and actions (the values of Marker.msg's constants).
enum MarkerType : int32_t {
  kArrow = 0,
  kCube = 1,
  kSphere = 2,
  kCylinder = 3,
  kLineStrip = 4,
  kLineList = 5,
  kTextViewFacing = 9,
};
enum MarkerAction : int32_t { kAdd = 0, kDelete = 2, kDeleteAll = 3 };

/// @brief A point [m].
struct P3 {
  double x = 0, y = 0, z = 0;
};
/// @brief A planar pose: position [m], heading [rad].
struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};
/// @brief RGBA, components 0..1.
struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
};

/// @brief One marker, with the fields ffrs sets (the others stay empty / zero).
struct MarkerSpec {
  std::string ns;
  int32_t id = 0;
  int32_t type = kLineStrip;
  int32_t action = kAdd;
  P3 position;                           ///< [m]
  double orientation[4] = {0, 0, 0, 1};  ///< quaternion x, y, z, w
  P3 scale{1, 1, 1};                     ///< [m]; lines: x is the width
  Rgba color;
  std::vector<P3> points;  ///< [m] lines
  std::string text;
};

/// @brief A robot's rectangle about its rear axle [m] (as ffrs_core's Footprint).
struct FootprintSpec {
  double length = 3.0;
  double width = 2.0;
  double rear_overhang = 0.5;  ///< rear axle to rear edge
};

/// @brief A hazard zone: a circle (center, radius) or a polygon.
struct ZoneShape {
  std::string id;
  bool circle = true;
  P3 center;                ///< [m]
  double radius = 0;        ///< [m]
  std::vector<P3> polygon;  ///< [m] vertices, not closed
};

/// @brief A fire with its heat zones (from the coordinator's mission status).
struct FireShape {
  P3 center;                     ///< [m]
  double radius = 0;             ///< [m] burning area
  double robot_zone_radius = 0;  ///< [m] robots' heat limit, 0: unknown
  double hose_zone_radius = 0;   ///< [m] hose's heat limit, 0: unknown
};

/// @brief What the bridge knows from DDS.
struct Scene {
  std::vector<ZoneShape> zones;
  std::optional<FireShape> fire;
  std::optional<Pose2> shooting_pose;
  std::string mission_id;  ///< the mission of fire and shooting pose
  std::vector<Pose2> plan, shooter_route, hose_route, rollback_route;
  std::vector<P3> laid_hose;
  std::optional<Pose2> shooter_pose, hose_pose;
};

/// @brief How the scene is drawn.
struct MarkerStyle {
  FootprintSpec footprint;
  double footprint_step = 5.0;  ///< [m] between footprints along a route (> 0)
  double z = 0.1;               ///< [m] height of lines and outlines above the map
  int circle_segments = 48;     ///< segments of a circle outline
};

/// @brief Namespaces of the markers (ns).
inline constexpr const char* kNsZones = "hazard_zones";
inline constexpr const char* kNsFire = "fire";
inline constexpr const char* kNsShootingPose = "shooting_pose";
inline constexpr const char* kNsRoutes = "routes";
inline constexpr const char* kNsFootprints = "footprints";
inline constexpr const char* kNsHose = "hose";
inline constexpr const char* kNsRobots = "robots";

/// @brief Marker ids within kNsRoutes and kNsFootprints.
enum RouteId : int32_t { kRoutePlan = 0, kRouteShooter = 1, kRouteHose = 2, kRouteRollback = 3 };

/// @brief The markers of a scene: first a DELETEALL (each array replaces the previous one),
/// then one marker per zone outline (LINE_STRIP, closed; ids in zone order), the fire (CYLINDER
/// of its radius, id 0) and its heat zone circles (LINE_STRIP, ids 1 robots, 2 hose), the
/// shooting pose (ARROW), the routes (LINE_STRIP, RouteId) and their footprints (LINE_LIST of
/// rectangles every footprint_step along the route and at its end, RouteId), the laid hose
/// (LINE_STRIP) and the robots (LINE_STRIP rectangles, ids 0 shooter, 1 hose). Empty parts are
/// left out.
std::vector<MarkerSpec> scene_markers(const Scene& scene, const MarkerStyle& style);

/// @brief The corners of a footprint at `pose`, counter-clockwise from rear right [m].
std::vector<P3> footprint_corners(const Pose2& pose, const FootprintSpec& fp, double z);

}  // namespace ffrs::bridge
