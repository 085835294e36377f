// ffrs_plan: one planning query on a map file -> path CSV and a picture (SVG, and PNG when
// rsvg-convert is available) of the map, the footprints along the path and the curvature along
// the path against the limit (as in the reference paper's Fig. 6-8).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <optional>

#include "ffrs_core/path_metrics.hpp"
#include "ffrs_core/planner.hpp"
#include "ffrs_io/csv_io.hpp"
#include "ffrs_io/map_io.hpp"
#include "ffrs_io/pose_text.hpp"
#include "ffrs_io/svg_plot.hpp"
#include "ffrs_io/vehicle_profile.hpp"
#include "tool_common.hpp"

#ifndef FFRS_DEFAULT_MAP
#define FFRS_DEFAULT_MAP ""
#endif

int main(int argc, char** argv) {
  CLI::App app{"ffrs_plan: plan one path on a map and draw it"};
  std::string map_path = FFRS_DEFAULT_MAP;
  // Default query on the default petrochemical map: from the staging yard to a tank-farm road.
  std::string start_s = "20,10,90", goal_s = "262,118,-90", out_dir = "out", smoother;
  ffrs::PlannerParams params;
  bool compare = false;
  app.add_option("--map", map_path, "map YAML (ROS map_server format)");
  app.add_option("--start", start_s, "start pose x,y,yaw_deg (rear-axle centre, map frame)");
  app.add_option("--goal", goal_s, "goal pose x,y,yaw_deg");
  app.add_option("--out", out_dir, "output folder");
  app.add_option("--smoother", smoother,
                 "original | original_wk1 | proposed (default: the profile's, or proposed)")
      ->check(CLI::IsMember({"original", "original_wk1", "proposed"}));
  app.add_flag("--compare", compare, "also draw the unsmoothed search path");
  std::string profile_path;
  std::optional<double> length, width, overhang, kappa, budget;
  app.add_option("--profile", profile_path,
                 "vehicle profile YAML (config/profiles); the options below override it");
  app.add_option("--length", length, "robot length [m]");
  app.add_option("--width", width, "robot width [m]");
  app.add_option("--rear-overhang", overhang, "rear overhang [m]");
  app.add_option("--kappa-max", kappa, "maximum curvature [1/m]");
  app.add_option("--time-budget", budget, "search time budget [s]");
  CLI11_PARSE(app, argc, argv);

  std::string err;
  const auto start = ffrs::io::parse_pose_deg(start_s, &err);
  if (!start) {
    std::cerr << "ffrs_plan: --start " << err << "\n";
    return 2;
  }
  const auto goal = ffrs::io::parse_pose_deg(goal_s, &err);
  if (!goal) {
    std::cerr << "ffrs_plan: --goal " << err << "\n";
    return 2;
  }
  if (map_path.empty()) {
    std::cerr << "ffrs_plan: no --map given and no default map compiled in\n";
    return 2;
  }
  auto grid = ffrs::io::load_map_yaml(map_path, &err);
  if (!grid) {
    std::cerr << "ffrs_plan: " << err << "\n";
    return 2;
  }
  if (!profile_path.empty()) {
    ffrs::io::VehicleProfile profile;
    if (!ffrs::io::load_vehicle_profile(profile_path, &profile, &err)) {
      std::cerr << "ffrs_plan: profile: " << err << "\n";
      return 2;
    }
    params = profile.params;
    std::printf("profile: %s (%s)\n", profile.name.c_str(), profile.description.c_str());
  }
  if (length) params.robot.footprint.length = *length;
  if (width) params.robot.footprint.width = *width;
  if (overhang) params.robot.footprint.rear_overhang = *overhang;
  if (kappa) params.robot.kappa_max = *kappa;
  if (budget) params.search.time_budget = *budget;
  if (!smoother.empty()) ffrs::parse_smoother_mode(smoother, &params.smoother.mode);
  smoother = ffrs::to_string(params.smoother.mode);
  if (!ffrs::validate(params, &err)) {
    std::cerr << "ffrs_plan: bad parameters: " << err << "\n";
    return 2;
  }
  auto ctx = std::make_shared<const ffrs::MapContext>(std::move(*grid));
  ffrs::Planner planner(ctx, params);
  const ffrs::PlanResult r = planner.plan(*start, *goal);
  std::printf("status: %s\n", ffrs::to_string(r.status));
  if (!r.reason.empty()) std::printf("reason: %s\n", r.reason.c_str());
  if (r.status != ffrs::PlanStatus::kOk) return 1;

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  const std::string csv = out_dir + "/path.csv", svg = out_dir + "/plan.svg",
                    png = out_dir + "/plan.png";
  if (!ffrs::io::write_path_csv(csv, r.path, &err)) {
    std::cerr << "ffrs_plan: " << err << "\n";
    return 2;
  }
  const ffrs::PathEvaluation e = ffrs::evaluate_path(ctx->grid, params.robot.footprint,
                                                     params.robot.kappa_max, r.path, *start, *goal);
  ffrs::io::PlotInput in;
  char title[256];
  std::snprintf(title, sizeof title, "ffrs_plan (%s): %.1f m, %zu points, max curvature %.4f 1/m",
                smoother.c_str(), e.length, r.path.size(), e.max_kappa);
  in.title = title;
  in.start = *start;
  in.goal = *goal;
  in.kappa_max = params.robot.kappa_max;
  in.footprint = params.robot.footprint;
  if (compare) in.paths.push_back({"search (unsmoothed)", "#999999", r.raw_path, false, 5.0});
  in.paths.push_back({std::string("path (") + smoother + ")", "#1f77b4", r.path, true, 4.0});
  if (!ffrs::io::write_plan_svg(svg, ctx->grid, in, &err)) {
    std::cerr << "ffrs_plan: " << err << "\n";
    return 2;
  }
  std::printf("length: %.2f m (Dubins distance %.2f m, ratio %.3f)\n", e.length, e.dubins_length,
              e.length_ratio);
  std::printf("max curvature: %.4f 1/m (limit %.3f), erroneous points: %d\n", e.max_kappa,
              params.robot.kappa_max, e.erroneous_points);
  std::printf("heading error at goal: %.3f deg, at start: %.3f deg\n", e.goal_heading_err_deg,
              e.start_heading_err_deg);
  std::printf("collision: %s, reverse: %s\n", e.collision ? "YES" : "no", e.reverse ? "YES" : "no");
  std::printf("time: %.2f ms (search %.2f ms, smoothing+validation %.2f ms), %zu expansions\n",
              r.total_ms, r.search_ms, r.smooth_ms, r.expansions);
  std::printf("path: %s\npicture: %s\n", csv.c_str(), svg.c_str());
  if (ffrs::io::rsvg_convert_available()) {
    if (ffrs::io::svg_to_png(svg, png, &err))
      std::printf("picture: %s\n", png.c_str());
    else
      std::fprintf(stderr, "ffrs_plan: PNG conversion failed: %s\n", err.c_str());
  }
  return 0;
}
