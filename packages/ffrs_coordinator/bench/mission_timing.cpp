// ffrs_mission_bench: plans missions on a map and prints per-mission outcomes and the
// distribution of the whole-mission planning time. Not installed; a development tool.
//
//   ffrs_mission_bench [--map MAP.yaml] [--random N] [--seed S] [--repeat R]
//                           [--svg FILE]   (figure of the first planned mission)
//                           [--exhaustive] (plan every source heading)
//                           [--draw M] [--zoom HALF_SIZE_M] [--show] (print requests)
//
// Without --random it plans a fixed set of missions from the staging yard of the default map.
// Random missions: target poses anywhere with a free footprint, the robots' starts (free 8 m
// ahead) and the water source in the staging yard (x 5..55 m, y 4..19 m).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "ffrs_coordinator/geometry.hpp"
#include "ffrs_coordinator/mission_planner.hpp"
#include "ffrs_core/path_metrics.hpp"
#include "ffrs_io/map_io.hpp"
#include "ffrs_io/svg_plot.hpp"

using namespace ffrs;
using namespace ffrs::coordinator;

namespace {

double deg(double d) { return d * kPi / 180.0; }

MissionRequest mission(double tx, double ty, double tyaw_deg, double wx, double wy) {
  MissionRequest r;
  r.shooter_pose = {20.0, 10.0, deg(90)};
  r.hose_pose = {20.0, 4.0, deg(90)};
  r.target = {tx, ty, deg(tyaw_deg)};
  r.water_source = {wx, wy};
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string map_path = FFRS_COORDINATOR_TEST_MAP, svg;
  int random_n = 0, repeat = 1;
  bool exhaustive = false;
  int draw = -1;      // mission to draw whatever its state (default: the first planned one)
  double zoom = 0.0;  // > 0: draw only the window of this half size [m] around the target
  bool show = false;  // print each request
  unsigned seed = 1;
  CLI::App app{"ffrs_mission_bench: mission planning time on a map (see the file comment)"};
  app.add_option("--map", map_path, "map YAML (ROS map_server format)");
  app.add_option("--random", random_n, "random missions (0: the fixed set)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seed", seed, "random seed");
  app.add_option("--repeat", repeat, "plan each mission this many times")
      ->check(CLI::PositiveNumber);
  app.add_option("--svg", svg, "figure of the first planned mission (or of --draw)");
  app.add_flag("--exhaustive", exhaustive, "plan every source heading");
  app.add_option("--draw", draw, "mission to draw whatever its state");
  app.add_option("--zoom", zoom, "[m] draw only this half size around the target")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--show", show, "print each request");
  CLI11_PARSE(app, argc, argv);
  std::string err;
  auto grid = io::load_map_yaml(map_path, &err);
  if (!grid) {
    std::fprintf(stderr, "map: %s\n", err.c_str());
    return 2;
  }
  auto ctx = std::make_shared<const MapContext>(std::move(*grid));
  MissionPlannerConfig cfg;
  cfg.source_heading_exhaustive = exhaustive;
  MissionPlanner mp(ctx, cfg);
  if (!mp.config_error().empty()) {
    std::fprintf(stderr, "config: %s\n", mp.config_error().c_str());
    return 2;
  }
  std::vector<MissionRequest> missions;
  if (random_n <= 0) {
    missions = {mission(150, 30, 0, 40, 8),    mission(120, 60, 90, 45, 12),
                mission(200, 40, -90, 30, 15), mission(100, 10, 180, 50, 6),
                mission(170, 70, 45, 35, 10),  mission(262, 118, -90, 40, 8)};
  } else {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(5, 295), uy(5, 145), uyaw(-kPi, kPi);
    std::uniform_real_distribution<double> yx(5, 55), yy(4, 19);
    CollisionChecker chk(ctx, cfg.shooter_robot.footprint, 0.2);
    auto free_pose = [&](std::uniform_real_distribution<double>& dx,
                         std::uniform_real_distribution<double>& dy) {
      for (;;) {
        Pose2D p{dx(rng), dy(rng), uyaw(rng)};
        if (chk.pose_free(p)) return p;
      }
    };
    // A start a forward-only robot can leave: the 8 m straight ahead are free as well.
    auto free_start = [&]() {
      for (;;) {
        const Pose2D p = free_pose(yx, yy);
        bool ok = true;
        for (double d = 2.0; ok && d <= 8.0; d += 2.0)
          ok = chk.pose_free(p.x + d * std::cos(p.yaw), p.y + d * std::sin(p.yaw), p.yaw);
        if (ok) return p;
      }
    };
    for (int k = 0; k < random_n; ++k) {
      MissionRequest r;
      r.mission_id = "random-" + std::to_string(k);
      r.shooter_pose = free_start();
      for (;;) {  // hose robot apart from the shooter
        r.hose_pose = free_start();
        if (rect_separation(footprint_rect(cfg.shooter_robot.footprint, r.shooter_pose),
                            footprint_rect(cfg.hose_robot.footprint, r.hose_pose)) > 1.0)
          break;
      }
      r.target = free_pose(ux, uy);
      for (;;) {
        const Pose2D w = free_pose(yx, yy);
        r.water_source = {w.x, w.y};
        if (std::hypot(w.x - r.shooter_pose.x, w.y - r.shooter_pose.y) > 4 &&
            std::hypot(w.x - r.hose_pose.x, w.y - r.hose_pose.y) > 4)
          break;
      }
      missions.push_back(r);
    }
  }
  std::vector<double> times, times_ok;
  int planned = 0;
  bool drawn = false;
  std::printf("%-10s %-9s %8s %6s %6s %6s %6s %7s %7s %7s %7s %6s %s\n", "mission", "state",
              "plan_ms", "sh_ms", "ho_ms", "map_ms", "rb_ms", "shoot_m", "hose_m", "rollb_m",
              "used_m", "plans", "reason");
  for (std::size_t m = 0; m < missions.size(); ++m) {
    MissionPlan p;
    for (int r = 0; r < repeat; ++r) {
      p = mp.plan(missions[m]);
      times.push_back(p.timing.total_ms);
      if (p.state == MissionState::kPlanned) times_ok.push_back(p.timing.total_ms);
    }
    if (p.state == MissionState::kPlanned) ++planned;
    std::printf("%-10zu %-9s %8.1f %6.1f %6.1f %6.1f %6.1f %7.1f %7.1f %7.1f %7.1f %6d %s\n", m,
                to_string(p.state), p.timing.total_ms, p.timing.shooter_ms, p.timing.hose_ms,
                p.timing.map_ms, p.timing.rollback_ms, p.shooter_length, p.hose_route_length,
                p.rollback_length, p.hose_used, p.timing.core_plans,
                p.reason.substr(0, 150).c_str());
    for (const std::string& n : p.notes) std::printf("    note: %s\n", n.substr(0, 400).c_str());
    if (show) {
      const MissionRequest& q = missions[m];
      std::printf(
          "    request: shooter %.3f,%.3f,%.2f hose %.3f,%.3f,%.2f target %.3f,%.3f,%.2f "
          "source %.3f,%.3f [deg]\n",
          q.shooter_pose.x, q.shooter_pose.y, q.shooter_pose.yaw * 180 / kPi, q.hose_pose.x,
          q.hose_pose.y, q.hose_pose.yaw * 180 / kPi, q.target.x, q.target.y,
          q.target.yaw * 180 / kPi, q.water_source.x, q.water_source.y);
    }
    const bool want = draw >= 0 ? static_cast<int>(m) == draw : p.state == MissionState::kPlanned;
    if (!svg.empty() && !drawn && want) {
      drawn = true;
      io::PlotInput in;
      in.title = "mission " + std::to_string(m) + ": shooter, hose robot, rollback, laid hose";
      in.paths.push_back({"shooter route", "#1f77b4", p.shooter_route, true, 8.0});
      in.paths.push_back({"hose robot route", "#2ca02c", p.hose_route, false, 8.0});
      in.paths.push_back({"rollback", "#ff7f0e", p.rollback_route, true, 8.0});
      in.paths.push_back({"laid hose", "#d62728", p.laid_hose.points, false, 8.0});
      in.start = missions[m].shooter_pose;
      in.goal = missions[m].target;
      const GridMap* gm = &ctx->grid;
      std::optional<GridMap> window;
      if (zoom > 0) {  // crop the map and the paths to a window around the target
        const GridMap& g = ctx->grid;
        const int i0 = std::max(0, g.cell_x(missions[m].target.x - zoom));
        const int j0 = std::max(0, g.cell_y(missions[m].target.y - zoom));
        const int i1 = std::min(g.width() - 1, g.cell_x(missions[m].target.x + zoom));
        const int j1 = std::min(g.height() - 1, g.cell_y(missions[m].target.y + zoom));
        std::vector<std::uint8_t> cells;
        for (int j = j0; j <= j1; ++j)
          for (int i = i0; i <= i1; ++i) cells.push_back(g.blocked(i, j) ? 1 : 0);
        const Point2 o{g.origin().x + i0 * g.resolution(), g.origin().y + j0 * g.resolution()};
        window = GridMap::create(i1 - i0 + 1, j1 - j0 + 1, g.resolution(), o, cells, &err);
        gm = &*window;
        for (auto& pp : in.paths) {
          Path kept;
          for (const Pose2D& q : pp.poses)
            if (window->contains(q.x, q.y))
              kept.push_back(q);
            else if (!kept.empty())
              break;
          pp.poses = kept;
        }
        in.start.reset();
        in.curvature_panel = false;
      }
      if (!io::write_plan_svg(svg, *gm, in, &err)) std::fprintf(stderr, "svg: %s\n", err.c_str());
    }
  }
  const Stats st = compute_stats(times), so = compute_stats(times_ok);
  std::printf("\nmissions %zu, planned %d (%.1f %%), repeats %d\n", missions.size(), planned,
              100.0 * planned / std::max<std::size_t>(1, missions.size()), repeat);
  std::printf("plan time, all     [ms]: p50 %.1f  p90 %.1f  p99 %.1f  max %.1f  mean %.1f\n",
              st.p50, st.p90, st.p99, st.max, st.mean);
  std::printf("plan time, planned [ms]: p50 %.1f  p90 %.1f  p99 %.1f  max %.1f  mean %.1f\n",
              so.p50, so.p90, so.p99, so.max, so.mean);
  return 0;
}
