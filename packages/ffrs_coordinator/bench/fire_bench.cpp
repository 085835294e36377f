// ffrs_fire_bench: random fire missions on a map. For each, the coordinator chooses the shooting
// pose and plans both robots' routes and the hose; prints one line per mission, the outcome
// counts and the distribution of the planning time, and can write every mission (request,
// configuration, chosen pose, candidates, routes, hose) as JSON for an independent check
// (test/ffrs_system_tests/check_fire_missions.py).
//
//   ffrs_fire_bench [--map MAP.yaml] [--fires N] [--seed S] [--json FILE] [--exhaustive]
//                   [--bearing-step DEG] [--ring-step M] [--offsets DEG,DEG,...]
//                   [--improve S] [--max-plans N] [--list] [--compare] [--quiet]
// --exhaustive plans every candidate that meets the static rules (brute force); --list prints
// every candidate planned (its bound and objective) and the time of each stage.
//
// Random fire missions: the shooter starts at a free pose with 8 m free ahead, the hose robot
// 6 m behind it (or anywhere free within 20 m), the water source at a free point within 30 m of
// the shooter; the fire's centre 40 to 200 m from the shooter, on an obstacle (a burning tank
// or building) in half of the missions, radius 2 to 8 m, heat release rate unknown (from the
// area) in half of them, else 5 to 100 MW; wind in half of them, 1 to 8 m/s from any direction.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ffrs_coordinator/geometry.hpp"
#include "ffrs_coordinator/mission_planner.hpp"
#include "ffrs_core/path_metrics.hpp"
#include "ffrs_io/map_io.hpp"

using namespace ffrs;
using namespace ffrs::coordinator;

namespace {

double deg(double d) { return d * kPi / 180.0; }

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      o += '\\', o += c;
    else if (static_cast<unsigned char>(c) < 0x20)
      o += ' ';
    else
      o += c;
  }
  return o + "\"";
}

std::string path_json(const Path& p) {
  std::string s = "[";
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (i) s += ",";
    s += "[" + num(p[i].x) + "," + num(p[i].y) + "," + num(p[i].yaw) + "]";
  }
  return s + "]";
}

std::string pose_json(const Pose2D& p) {
  return "[" + num(p.x) + "," + num(p.y) + "," + num(p.yaw) + "]";
}

std::string foot_json(const Footprint& f) {
  return "{\"length\":" + num(f.length) + ",\"width\":" + num(f.width) +
         ",\"rear_overhang\":" + num(f.rear_overhang) + "}";
}

}  // namespace

int main(int argc, char** argv) {
  std::string map_path = FFRS_COORDINATOR_TEST_MAP, json;
  int n = 20;
  unsigned seed = 1;
  bool exhaustive = false, quiet = false, list = false, compare = false;
  double bearing_step = -1, ring_step = -1, improve = -1;
  int max_plans = 0;
  std::vector<double> offsets;
  std::vector<double> offsets_deg;
  CLI::App app{"ffrs_fire_bench: random fire missions on a map (see the file comment)"};
  app.add_option("--map", map_path, "map YAML (ROS map_server format)");
  app.add_option("--fires", n, "fire missions")->check(CLI::Range(1, 1000000));
  app.add_option("--seed", seed, "random seed");
  app.add_option("--json", json, "write every mission as JSON for the independent check");
  app.add_flag("--exhaustive", exhaustive, "plan every candidate meeting the static rules");
  app.add_option("--bearing-step", bearing_step, "[deg] between candidate positions on a ring")
      ->check(CLI::PositiveNumber);
  app.add_option("--ring-step", ring_step, "[m] between candidate rings")
      ->check(CLI::PositiveNumber);
  app.add_option("--offsets", offsets_deg, "[deg] heading offsets, comma-separated")
      ->delimiter(',');
  app.add_option("--improve", improve, "[s] improve_time_budget")->check(CLI::NonNegativeNumber);
  app.add_option("--max-plans", max_plans, "most candidates planned in full")
      ->check(CLI::PositiveNumber);
  app.add_flag("--list", list, "print every candidate planned and the time of each stage");
  app.add_flag("--compare", compare, "plan every mission again by brute force");
  app.add_flag("--quiet", quiet, "no line per mission");
  CLI11_PARSE(app, argc, argv);
  for (double d : offsets_deg) offsets.push_back(deg(d));
  std::string err;
  auto grid = io::load_map_yaml(map_path, &err);
  if (!grid) {
    std::fprintf(stderr, "map: %s\n", err.c_str());
    return 2;
  }
  auto ctx = std::make_shared<const MapContext>(std::move(*grid));
  MissionPlannerConfig cfg;
  cfg.fire.exhaustive = exhaustive;
  if (bearing_step > 0) cfg.fire.bearing_step = deg(bearing_step);
  if (ring_step > 0) cfg.fire.ring_step = ring_step;
  if (!offsets.empty()) cfg.fire.heading_offsets = offsets;
  if (improve >= 0) cfg.fire.improve_time_budget = improve;
  if (max_plans > 0) cfg.fire.max_full_plans = max_plans;
  if (exhaustive) cfg.mission_time_budget = 3600.0;
  MissionPlanner mp(ctx, cfg);
  if (!mp.config_error().empty()) {
    std::fprintf(stderr, "config: %s\n", mp.config_error().c_str());
    return 2;
  }
  // --compare: the same missions planned again by brute force over the candidates.
  MissionPlannerConfig brute_cfg = cfg;
  brute_cfg.fire.exhaustive = true;
  brute_cfg.mission_time_budget = 3600.0;
  MissionPlanner brute(ctx, brute_cfg);
  std::vector<double> ratios;
  int brute_only = 0;
  const GridMap& g = ctx->grid;
  const double x0 = g.origin().x, y0 = g.origin().y, x1 = x0 + g.size_x(), y1 = y0 + g.size_y();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(x0 + 3, x1 - 3), uy(y0 + 3, y1 - 3), uyaw(-kPi, kPi),
      u01(0, 1);
  CollisionChecker chk(ctx, cfg.shooter_robot.footprint, 0.3);
  auto free_start = [&]() {
    for (;;) {
      const Pose2D p{ux(rng), uy(rng), uyaw(rng)};
      bool ok = chk.pose_free(p);
      for (double d = 2.0; ok && d <= 8.0; d += 2.0)
        ok = chk.pose_free(p.x + d * std::cos(p.yaw), p.y + d * std::sin(p.yaw), p.yaw);
      if (ok) return p;
    }
  };
  std::vector<MissionRequest> missions;
  for (int k = 0; k < n; ++k) {
    MissionRequest r;
    r.mission_id = "fire-" + std::to_string(k);
    for (;;) {
      r.shooter_pose = free_start();
      const Pose2D& s = r.shooter_pose;
      r.hose_pose = {s.x - 6.0 * std::cos(s.yaw), s.y - 6.0 * std::sin(s.yaw), s.yaw};
      bool ok = chk.pose_free(r.hose_pose);
      for (int t = 0; !ok && t < 200; ++t) {
        const Pose2D h{s.x + (u01(rng) - 0.5) * 40, s.y + (u01(rng) - 0.5) * 40, uyaw(rng)};
        ok = chk.pose_free(h) && rect_separation(footprint_rect(cfg.shooter_robot.footprint, s),
                                                 footprint_rect(cfg.hose_robot.footprint, h)) > 1.0;
        if (ok) r.hose_pose = h;
      }
      if (!ok) continue;
      bool src = false;
      for (int t = 0; !src && t < 500; ++t) {
        const Point2 w{s.x + (u01(rng) - 0.5) * 60, s.y + (u01(rng) - 0.5) * 60};
        if (!g.contains(w.x, w.y) || g.blocked(g.cell_x(w.x), g.cell_y(w.y))) continue;
        if (std::hypot(w.x - s.x, w.y - s.y) > 30 || std::hypot(w.x - s.x, w.y - s.y) < 4 ||
            std::hypot(w.x - r.hose_pose.x, w.y - r.hose_pose.y) < 4)
          continue;
        r.water_source = w;
        src = true;
      }
      if (src) break;
    }
    Fire f;
    const bool on_obstacle = u01(rng) < 0.5;
    for (;;) {
      f.center = {ux(rng), uy(rng)};
      const double d = std::hypot(f.center.x - r.shooter_pose.x, f.center.y - r.shooter_pose.y);
      if (d < 40 || d > 200) continue;
      if (g.blocked(g.cell_x(f.center.x), g.cell_y(f.center.y)) == on_obstacle) break;
    }
    f.radius = 2.0 + 6.0 * u01(rng);
    f.heat_release_rate = u01(rng) < 0.5 ? 0.0 : 5e3 + 95e3 * u01(rng);
    if (u01(rng) < 0.5) {
      f.wind_direction = uyaw(rng);
      f.wind_speed = 1.0 + 7.0 * u01(rng);
    }
    r.fire = f;
    missions.push_back(r);
  }

  std::ofstream js;
  if (!json.empty()) {
    js.open(json);
    if (!js) {
      std::fprintf(stderr, "cannot write %s\n", json.c_str());
      return 2;
    }
    const FireParams& fp = cfg.fire;
    js << "{\"map\":" << quoted(map_path)
       << ",\"config\":{\"shooter_footprint\":" << foot_json(cfg.shooter_robot.footprint)
       << ",\"hose_footprint\":" << foot_json(cfg.hose_robot.footprint)
       << ",\"kappa_max\":" << num(cfg.shooter_robot.kappa_max)
       << ",\"hose_kappa_max\":" << num(cfg.hose.kappa_max)
       << ",\"hose_end_slack\":" << num(cfg.hose_end_slack)
       << ",\"range_min\":" << num(fp.range_min) << ",\"range_max\":" << num(fp.range_max)
       << ",\"yaw_range\":" << num(fp.yaw_range) << ",\"cannon_offset\":" << num(fp.cannon_offset)
       << ",\"radiant_fraction\":" << num(fp.radiant_fraction)
       << ",\"hrr_per_area\":" << num(fp.hrr_per_area)
       << ",\"robot_heat_limit\":" << num(fp.robot_heat_limit)
       << ",\"hose_heat_limit\":" << num(fp.hose_heat_limit)
       << ",\"wind_min_speed\":" << num(fp.wind_min_speed)
       << ",\"downwind_half_angle\":" << num(fp.downwind_half_angle)
       << ",\"los_margin\":" << num(fp.los_margin) << ",\"heat_weight\":" << num(fp.heat_weight)
       << "},\"missions\":[\n";
  }
  std::vector<double> times;
  std::vector<int> by_rejection(16, 0);
  int planned = 0;
  if (!quiet)
    std::printf("%-8s %-9s %8s %5s %6s %8s %8s  %s\n", "mission", "state", "plan_ms", "full",
                "cands", "J_s", "flux", "reason");
  for (std::size_t m = 0; m < missions.size(); ++m) {
    const MissionRequest& r = missions[m];
    MissionPlan p = mp.plan(r);
    times.push_back(p.timing.total_ms);
    if (p.state == MissionState::kPlanned)
      ++planned;
    else
      ++by_rejection[static_cast<std::size_t>(p.rejection)];
    const FireReport* fr = p.fire ? &*p.fire : nullptr;
    if (!quiet)
      std::printf(
          "%-8zu %-9s %8.1f %5d %6zu %8.1f %8.2f  %s\n", m, to_string(p.state), p.timing.total_ms,
          fr ? fr->full_plans : 0, fr ? fr->candidates.size() : 0, fr ? fr->objective : 0.0,
          fr ? fr->flux : 0.0,
          (p.state == MissionState::kPlanned ? (fr ? fr->summary : std::string()) : p.reason)
              .substr(0, 200)
              .c_str());
    if (compare) {
      const MissionPlan b = brute.plan(r);
      if (b.state == MissionState::kPlanned && p.state == MissionState::kPlanned) {
        ratios.push_back(p.fire->objective / b.fire->objective);
        std::printf("    brute force: J %.1f s (%d plans, %.0f ms), chosen / best %.4f\n",
                    b.fire->objective, b.fire->full_plans, b.timing.total_ms, ratios.back());
      } else if (b.state == MissionState::kPlanned) {
        ++brute_only;
        std::printf("    brute force: J %.1f s, the default choice found none\n",
                    b.fire->objective);
      }
    }
    if (list)
      std::printf("    time [ms]: shooter %.1f hose %.1f map %.1f rollback %.1f, core plans %d\n",
                  p.timing.shooter_ms, p.timing.hose_ms, p.timing.map_ms, p.timing.rollback_ms,
                  p.timing.core_plans);
    if (list && fr)
      for (std::size_t k = 0; k < fr->candidates.size(); ++k) {
        const FireCandidate& c = fr->candidates[k];
        if (c.verdict == CandidateVerdict::kChosen || c.verdict == CandidateVerdict::kQualified ||
            c.verdict == CandidateVerdict::kMissionFailed || c.verdict == CandidateVerdict::kWorse)
          std::printf(
              "    cand %-14s bound %7.1f J %7.1f  (%.1f, %.1f, %.0f deg) #%zu %.1f ms approach "
              "%.1f rollback %.1f %s\n",
              to_string(c.verdict), c.bound, c.objective, c.pose.x, c.pose.y,
              c.pose.yaw * 180 / kPi, k, c.plan_ms, c.approach_time, c.rollback_time,
              c.reason.substr(0, 100).c_str());
      }
    if (js) {
      const Fire& f = *r.fire;
      js << (m ? ",\n" : "") << "{\"id\":" << quoted(r.mission_id)
         << ",\"shooter_pose\":" << pose_json(r.shooter_pose)
         << ",\"hose_pose\":" << pose_json(r.hose_pose) << ",\"water_source\":["
         << num(r.water_source.x) << "," << num(r.water_source.y)
         << "],\"hose_length\":" << num(hose_length_of(r)) << ",\"fire\":{\"x\":" << num(f.center.x)
         << ",\"y\":" << num(f.center.y) << ",\"radius\":" << num(f.radius)
         << ",\"hrr\":" << num(f.heat_release_rate)
         << ",\"wind_direction\":" << num(f.wind_direction)
         << ",\"wind_speed\":" << num(f.wind_speed) << "},\"state\":" << quoted(to_string(p.state))
         << ",\"rejection\":" << quoted(to_string(p.rejection))
         << ",\"reason\":" << quoted(p.state == MissionState::kPlanned ? "" : p.reason)
         << ",\"plan_ms\":" << num(p.timing.total_ms);
      if (fr) {
        js << ",\"summary\":" << quoted(fr->summary)
           << ",\"robot_zone_radius\":" << num(fr->robot_zone_radius)
           << ",\"hose_zone_radius\":" << num(fr->hose_zone_radius)
           << ",\"q_kw\":" << num(fr->heat_release_rate) << ",\"full_plans\":" << fr->full_plans
           << ",\"counts\":{";
        bool first = true;
        for (std::size_t v = 0; v < fr->counts.size(); ++v) {
          js << (first ? "" : ",") << quoted(to_string(static_cast<CandidateVerdict>(v))) << ":"
             << fr->counts[v];
          first = false;
        }
        js << "}";
      }
      if (p.state == MissionState::kPlanned && fr) {
        js << ",\"objective\":" << num(fr->objective) << ",\"mission_time\":" << num(p.mission_time)
           << ",\"chosen\":" << pose_json(fr->candidates[static_cast<std::size_t>(fr->chosen)].pose)
           << ",\"cannon\":[" << num(fr->cannon.x) << "," << num(fr->cannon.y) << "]"
           << ",\"hose_used\":" << num(p.hose_used)
           << ",\"shooter_route\":" << path_json(p.shooter_route)
           << ",\"hose_route\":" << path_json(p.hose_route)
           << ",\"rollback_route\":" << path_json(p.rollback_route)
           << ",\"laid_hose\":" << path_json(p.laid_hose.points);
      }
      js << "}";
    }
  }
  if (js) js << "\n]}\n";
  if (compare && !ratios.empty()) {
    const Stats sr = compute_stats(ratios);
    const auto within =
        std::count_if(ratios.begin(), ratios.end(), [](double x) { return x <= 1.05; });
    std::printf(
        "chosen / brute-force objective over %zu fires planned by both: p50 %.4f  p90 %.4f  "
        "max %.4f, within 5 %%: %td; planned by brute force only: %d\n",
        ratios.size(), sr.p50, sr.p90, sr.max, within, brute_only);
  }
  const Stats st = compute_stats(times);
  std::printf("\nfire missions %zu, planned %d (%.1f %%)", missions.size(), planned,
              100.0 * planned / std::max<std::size_t>(1, missions.size()));
  for (std::size_t k = 0; k < by_rejection.size(); ++k)
    if (by_rejection[k])
      std::printf(", %s %d", to_string(static_cast<Rejection>(k)), by_rejection[k]);
  std::printf("\nplan time [ms]: p50 %.1f  p90 %.1f  p99 %.1f  max %.1f  mean %.1f\n", st.p50,
              st.p90, st.p99, st.max, st.mean);
  return 0;
}
