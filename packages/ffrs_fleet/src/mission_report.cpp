#include "mission_report.hpp"

#include <algorithm>
#include <cmath>

#include "ffrs_core/path_metrics.hpp"
#include "ffrs_io/curvature.hpp"
#include "ffrs_io/svg_plot.hpp"

namespace ffrs::fleet {

RouteCheck check_route(const ffrs::Path& poses, const ffrs::GridMap* map,
                       const ffrs::Footprint* footprint) {
  RouteCheck c;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const double dx = poses[i].x - poses[i - 1].x, dy = poses[i].y - poses[i - 1].y;
    const double d = std::hypot(dx, dy);
    c.length += d;
    c.max_spacing = std::max(c.max_spacing, d);
    if (dx * std::cos(poses[i - 1].yaw) + dy * std::sin(poses[i - 1].yaw) < 0) c.reverse = true;
  }
  for (double k : ffrs::io::discrete_curvature(poses)) c.max_kappa = std::max(c.max_kappa, k);
  if (map && footprint) {
    c.collisions = 0;
    for (const ffrs::Pose2D& p : poses)
      if (ffrs::footprint_collides(*map, *footprint, p)) ++c.collisions;
  }
  return c;
}

double end_heading_error_deg(const ffrs::Path& poses, double yaw) {
  if (poses.size() < 2) return 180.0;
  const ffrs::Pose2D& a = poses[poses.size() - 2];
  const ffrs::Pose2D& b = poses.back();
  const double dir = std::atan2(b.y - a.y, b.x - a.x);
  return std::abs(std::remainder(dir - yaw, 2 * M_PI)) * 180.0 / M_PI;
}

bool write_mission_figure(const std::string& file, const ffrs::GridMap& map,
                          const std::vector<ReceivedRoute>& routes, const ffrs::Pose2D& target,
                          const ffrs::Footprint& footprint, double kappa_max,
                          const std::string& title, std::string* error) {
  struct Style {
    const char* name;
    const char* label;
    const char* color;
    bool footprints;
  };
  // Drawn in this order: the shooter's route last, on top of the hose robot's, which follows it.
  const Style styles[] = {{"laid_hose", "laid hose", "#d62728", false},
                          {"rollback", "hose robot rollback", "#ff7f0e", true},
                          {"hose", "hose robot route", "#2ca02c", true},
                          {"shooter", "shooter route", "#1f77b4", true}};
  ffrs::io::PlotInput in;
  in.title = title;
  in.kappa_max = kappa_max;
  in.footprint = footprint;
  in.goal = target;
  for (const Style& s : styles)
    for (const ReceivedRoute& r : routes)
      if (r.name == s.name && r.received && r.poses.size() >= 2)
        in.paths.push_back({s.label, s.color, r.poses, s.footprints, 10.0});
  for (const ReceivedRoute& r : routes)
    if (r.name == "shooter" && r.received && !r.poses.empty()) in.start = r.poses.front();
  const bool png = file.size() > 4 && file.compare(file.size() - 4, 4, ".png") == 0;
  const std::string svg = png ? file.substr(0, file.size() - 4) + ".svg" : file;
  if (!ffrs::io::write_plan_svg(svg, map, in, error)) return false;
  return !png || ffrs::io::svg_to_png(svg, file, error);
}

}  // namespace ffrs::fleet
