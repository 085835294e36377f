// Routes of one mission as received over DDS, their independent check and the mission figure
// (used by the ffrs_mission command-line tool).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ffrs_core/grid_map.hpp"
#include "ffrs_core/robot.hpp"
#include "ffrs_core/types.hpp"

namespace ffrs::fleet {

/// @brief One received route ("shooter", "hose", "rollback", "laid_hose").
struct ReceivedRoute {
  std::string name;
  bool received = false;
  ffrs::Path poses;  ///< [m, rad] in the map frame
};

/// @brief Independent figures of one route, computed from its poses alone.
struct RouteCheck {
  double length = 0.0;       ///< [m]
  double max_kappa = 0.0;    ///< [1/m] discrete curvature (bench README definition)
  double max_spacing = 0.0;  ///< [m] longest segment
  int collisions = -1;       ///< poses whose footprint hits a blocked cell; -1 without a map
  bool reverse = false;      ///< a segment points against its pose's yaw
};

/// @brief Checks one route; `map` may be null (no collision check). The laid hose is a curve,
/// not a vehicle: pass `footprint` = nullptr to skip the footprint test.
RouteCheck check_route(const ffrs::Path& poses, const ffrs::GridMap* map,
                       const ffrs::Footprint* footprint);

/// @brief [deg] in [0, 180]: direction of the last segment vs `yaw` [rad].
double end_heading_error_deg(const ffrs::Path& poses, double yaw);

/// @brief Writes the mission figure: map, shooter route with footprints (blue), hose robot's
/// route with footprints (green), rollback (orange), laid hose (red), the target, and the
/// curvature along each path against `kappa_max` [1/m]. `file` ending in .png also writes the
/// SVG beside it and converts it (rsvg-convert); otherwise an SVG is written.
bool write_mission_figure(const std::string& file, const ffrs::GridMap& map,
                          const std::vector<ReceivedRoute>& routes, const ffrs::Pose2D& target,
                          const ffrs::Footprint& footprint, double kappa_max,
                          const std::string& title, std::string* error);

}  // namespace ffrs::fleet
