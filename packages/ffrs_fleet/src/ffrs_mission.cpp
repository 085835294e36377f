// ffrs_mission: injects a mission (and, if given, the robots' poses), waits for the outcome
// (planned or rejected) and prints it. When planned it receives the routes, checks them on the
// map from the map topic (length, curvature, footprint collisions, heading at the target) and
// prints a summary; --out writes the routes as CSV, --picture draws the mission.
// With --fire instead of --target the coordinator chooses the shooting pose; the tool prints it
// with the time until water flows and the reason, and checks what it can recompute: the pose is
// the shooter route's end, the routes and the laid hose keep out of the announced heat zones,
// and the cannon sees the fire's edge over free cells of the received map.
// Exit code 0 for planned (and every received route passes the checks), 1 for rejected,
// superseded or a failed check, 3 on timeout.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>
#include <tuple>
#include <vector>

#include "ffrs_dds/cli_security.hpp"
#include "ffrs_dds/convert.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_dds/zones_msg.hpp"
#include "ffrs_interfaces/topics.hpp"
#include "ffrs_io/pose_text.hpp"
#include "ffrs_msgs/msg/Mission.h"
#include "ffrs_msgs/msg/MissionStatus.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "mission_report.hpp"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Path.h"

namespace {

/// Parses "a,b[,c...]" into exactly `n` numbers (strtod: "nan" and "inf" are numbers here; the
/// coordinator checks the values and answers with the reason).
bool parse_numbers(const std::string& text, std::size_t n, std::vector<double>* out) {
  out->clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size()) return false;
    out->push_back(v);
  }
  return out->size() == n && (text.empty() || text.back() != ',');
}

bool write_route_csv(const std::string& file, const ffrs::Path& poses) {
  std::ofstream f(file);
  f << "seq,x,y,yaw\n";
  char line[128];
  for (std::size_t q = 0; q < poses.size(); ++q) {
    std::snprintf(line, sizeof line, "%zu,%.6f,%.6f,%.9f\n", q, poses[q].x, poses[q].y,
                  poses[q].yaw);
    f << line;
  }
  return static_cast<bool>(f);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ffrs_mission: send a mission to the fleet coordinator and wait for the outcome"};
  std::string target_s, source_s, shooter_s, hose_s, id = "mission-1", prefix, out;
  double hose_length = 0, gap_min = 0, gap_max = 0, v_shooter = 0, v_hose = 0, timeout = 30;
  int domain = 0;
  std::string fire_s, wind_s;
  double hrr = 0, cannon_offset = 1.0, los_margin = 1.0;
  app.add_option("--target", target_s, "shooter target x,y,yaw_deg (or --fire)");
  app.add_option("--fire", fire_s,
                 "a fire x,y,radius [m] instead of --target: the coordinator chooses the pose");
  app.add_option("--hrr", hrr, "[kW] the fire's heat release rate (0: the coordinator's rate)");
  app.add_option("--wind", wind_s, "wind direction_deg,speed: where the air moves to, [m/s]");
  app.add_option("--cannon-offset", cannon_offset,
                 "[m] cannon ahead of the rear axle, for the line of sight check");
  app.add_option("--los-margin", los_margin,
                 "[m] part before the fire's edge not checked for sight (the coordinator's)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--source", source_s, "water source x,y[,yaw_deg]")->required();
  app.add_option("--shooter-pose", shooter_s, "publish the shooter's pose x,y,yaw_deg first");
  app.add_option("--hose-pose", hose_s, "publish the hose robot's pose x,y,yaw_deg first");
  int pose_readers = 1;
  app.add_option("--pose-readers", pose_readers,
                 "readers of each robot pose to wait for before writing it (the poses are "
                 "volatile: 2 when a bridge should draw the robots too; default 1, the "
                 "coordinator)")
      ->check(CLI::Range(1, 64));
  app.add_option("--id", id, "mission id");
  std::string pair_id, shooter_id = "shooter", hose_id = "hose";
  app.add_option("--pair", pair_id, "the robot pair to send (\"\": the coordinator assigns one)");
  app.add_option("--shooter-id", shooter_id,
                 "water-shooting robot id: its topics <id>/pose and <id>/plan (default shooter)");
  app.add_option("--hose-id", hose_id,
                 "hose robot id: <id>/pose, <id>/plan, <id>/rollback_plan, <id>/laid_hose "
                 "(default hose)");
  app.add_option("--hose-length", hose_length, "[m] (0: 300)");
  app.add_option("--gap-min", gap_min, "[m] (0: default)");
  app.add_option("--gap-max", gap_max, "[m] (0: default)");
  app.add_option("--shooter-speed", v_shooter, "[m/s] (0: default)");
  app.add_option("--hose-speed", v_hose, "[m/s] (0: default)");
  ffrs::dds::SecurityConfig security;
  ffrs::dds::add_participant_options(app, &domain, &prefix, &security);
  app.add_option("--timeout", timeout, "seconds to wait for the outcome");
  app.add_option("--out", out, "folder for the received routes (CSV)");
  std::string picture;
  double kappa_max = 0.2;
  ffrs::Footprint footprint;
  app.add_option("--picture", picture, "draw the planned mission (FILE.svg or FILE.png)");
  app.add_option("--kappa-max", kappa_max, "[1/m] curvature limit of the route checks")
      ->check(CLI::PositiveNumber);
  app.add_option("--robot-length", footprint.length, "[m] footprint of the route checks");
  app.add_option("--robot-width", footprint.width, "[m]");
  app.add_option("--rear-overhang", footprint.rear_overhang, "[m]");
  CLI11_PARSE(app, argc, argv);
  const bool fire_mission = !fire_s.empty();
  if (fire_mission == !target_s.empty()) {
    std::fprintf(stderr, "ffrs_mission: give exactly one of --target and --fire\n");
    return 2;
  }
  if (!fire_mission && (!wind_s.empty() || app.count("--hrr") > 0)) {
    std::fprintf(stderr, "ffrs_mission: --hrr and --wind need --fire\n");
    return 2;
  }
  std::vector<double> fire_v, wind_v = {0.0, 0.0};
  if (fire_mission && !parse_numbers(fire_s, 3, &fire_v)) {
    std::fprintf(stderr, "ffrs_mission: --fire expects x,y,radius (three numbers)\n");
    return 2;
  }
  if (!wind_s.empty() && !parse_numbers(wind_s, 2, &wind_v)) {
    std::fprintf(stderr, "ffrs_mission: --wind expects direction_deg,speed (two numbers)\n");
    return 2;
  }
  ffrs::Pose2D target{}, source{}, shooter{}, hose{};
  const bool source_heading = std::count(source_s.begin(), source_s.end(), ',') == 2;
  std::string perr;
  for (auto [text, out, name, yaw_optional] :
       {std::tuple{&target_s, &target, "--target", false},
        std::tuple{&source_s, &source, "--source", true},
        std::tuple{&shooter_s, &shooter, "--shooter-pose", false},
        std::tuple{&hose_s, &hose, "--hose-pose", false}}) {
    if (text->empty()) continue;
    const auto pose = ffrs::io::parse_pose_deg(*text, &perr, yaw_optional);
    if (!pose) {
      std::fprintf(stderr, "ffrs_mission: %s %s\n", name, perr.c_str());
      return 2;
    }
    *out = *pose;
  }
  if (!out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
  }
  ffrs::dds::warn_if_no_config("ffrs_mission");
  using ffrs::dds::ros_topic;
  try {
    ffrs::dds::Participant p(static_cast<dds_domainid_t>(domain), security);
    namespace topics = ffrs::topics;
    const dds_entity_t st_r =
        p.reader(&ffrs_msgs_msg_dds__MissionStatus__desc,
                 ros_topic(prefix, topics::kMissionStatus.name), topics::kMissionStatus.profile);
    const std::string route_names[] = {shooter_id + "/plan", hose_id + "/plan",
                                       hose_id + "/rollback_plan", hose_id + "/laid_hose"};
    std::vector<dds_entity_t> route_r;
    for (const std::string& t : route_names)
      route_r.push_back(p.reader(&nav_msgs_msg_dds__Path__desc, ros_topic(prefix, t),
                                 topics::kShooterPlan.profile));
    const dds_entity_t map_r = p.reader(&nav_msgs_msg_dds__OccupancyGrid__desc,
                                        ros_topic(prefix, topics::kMap.name), topics::kMap.profile);
    // Hazard zones, to check the routes against: optional (an identity that may not read them
    // still sends missions; the coordinator honours the zones either way).
    dds_entity_t zones_r = 0;
    try {
      zones_r = p.reader(&ffrs_msgs_msg_dds__HazardZones__desc,
                         ros_topic(prefix, topics::kHazardZones.name),
                         topics::reader_qos(topics::qos(topics::kHazardZones.profile)));
    } catch (const ffrs::dds::DdsError& e) {
      std::fprintf(stderr, "ffrs_mission: hazard zones not read (%s)\n", e.what());
    }
    if (!ffrs::dds::wait_for_writers(st_r, 1, timeout)) {
      std::printf("timeout: no coordinator found\n");
      return 3;
    }
    auto send_pose = [&](const std::string& robot, const ffrs::Pose2D& pose) {
      const dds_entity_t w =
          p.writer(&geometry_msgs_msg_dds__PoseStamped__desc, ros_topic(prefix, robot + "/pose"),
                   topics::kShooterPose.profile);
      if (!ffrs::dds::wait_for_readers(w, pose_readers, timeout)) {
        std::printf("timeout: %d reader(s) of %s/pose not found\n", pose_readers, robot.c_str());
        return false;
      }
      auto m = ffrs::dds::pose_stamped_now(pose, "map");
      ffrs::dds::check(dds_write(w, &m), "dds_write pose");
      return dds_wait_for_acks(w, DDS_SECS(timeout)) == 0;
    };
    if (!shooter_s.empty() && !send_pose(shooter_id, shooter)) return 3;
    if (!hose_s.empty() && !send_pose(hose_id, hose)) return 3;
    const dds_entity_t w =
        p.writer(&ffrs_msgs_msg_dds__Mission__desc, ros_topic(prefix, topics::kMission.name),
                 topics::kMission.profile);
    if (!ffrs::dds::wait_for_readers(w, 1, timeout)) return 3;
    ffrs_msgs_msg_dds__Mission_ m{};
    m.mission_id = id.data();
    m.shooter_id = shooter_id.data();
    m.hose_id = hose_id.data();
    m.pair_id = pair_id.data();
    // A fire mission names the fire's frame in the target's header; its pose is not used.
    m.target = ffrs::dds::pose_stamped_now(target, "map");
    if (fire_mission) {
      m.has_fire = true;
      m.fire.position.x = fire_v[0];
      m.fire.position.y = fire_v[1];
      m.fire.radius = fire_v[2];
      m.fire.heat_release_rate = hrr;
      m.fire.wind_direction = wind_v[0] * M_PI / 180.0;
      m.fire.wind_speed = wind_v[1];
    }
    m.water_source = ffrs::dds::pose_stamped_now(source, "map");
    m.water_source_has_heading = source_heading;
    m.hose_length = hose_length;
    m.gap_min = gap_min;
    m.gap_max = gap_max;
    m.shooter_speed = v_shooter;
    m.hose_speed = v_hose;
    // Receives the routes (written before the status, transient local) and the map, checks the
    // routes, prints the summary and writes the CSVs and the picture.
    ffrs::fleet::FireStatus fire_status;
    auto report = [&](const std::vector<dds_entity_t>& readers, dds_entity_t map_reader) {
      const char* names[] = {"shooter", "hose", "rollback", "laid_hose"};
      std::vector<ffrs::fleet::ReceivedRoute> routes;
      for (std::size_t k = 0; k < readers.size(); ++k) {
        ffrs::fleet::ReceivedRoute r{names[k], false, {}};
        for (int t = 0; t < 400 && !r.received; ++t) {
          ffrs::dds::take_each<nav_msgs_msg_dds__Path_>(readers[k], [&](const auto& path) {
            r.poses.clear();
            for (uint32_t q = 0; q < path.poses._length; ++q) {
              std::string e;
              if (auto pose = ffrs::dds::pose_from_msg(path.poses._buffer[q].pose, &e))
                r.poses.push_back(*pose);
            }
            r.received = r.poses.size() == path.poses._length;
          });
          if (!r.received) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        routes.push_back(std::move(r));
      }
      std::optional<ffrs::GridMap> grid;
      for (int t = 0; t < 200 && !grid; ++t) {
        ffrs::dds::take_each<nav_msgs_msg_dds__OccupancyGrid_>(map_reader, [&](const auto& msg) {
          std::string e;
          grid = ffrs::dds::grid_from_msg(msg, ffrs::dds::MapLimits{}, &e);
        });
        if (!grid) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      bool ok = true;
      std::printf("%-10s %8s %7s %11s %11s %10s\n", "route", "length", "points", "max kappa",
                  "max spacing", "collisions");
      for (const auto& r : routes) {
        if (!r.received) {
          std::printf("%-10s NOT received\n", r.name.c_str());
          ok = false;
          continue;
        }
        const bool vehicle = r.name != "laid_hose";
        const auto c = ffrs::fleet::check_route(r.poses, grid ? &*grid : nullptr,
                                                vehicle ? &footprint : nullptr);
        const std::string coll = c.collisions < 0 ? "-" : std::to_string(c.collisions);
        std::printf("%-10s %6.1f m %7zu %7.4f 1/m %9.2f m %10s%s\n", r.name.c_str(), c.length,
                    r.poses.size(), c.max_kappa, c.max_spacing, coll.c_str(),
                    vehicle && c.reverse ? "  REVERSE" : "");
        // The laid hose must not bend tighter than the limit either (5 m for 0.2 1/m).
        ok = ok && c.max_kappa <= kappa_max + 1e-9 && c.collisions <= 0 &&
             !(vehicle && c.reverse) && (!vehicle || c.max_spacing <= 1.0 + 1e-9);
        if (!out.empty() && !write_route_csv(out + "/" + r.name + ".csv", r.poses)) {
          std::fprintf(stderr, "ffrs_mission: cannot write %s/%s.csv\n", out.c_str(),
                       r.name.c_str());
          ok = false;
        }
      }
      // A fire mission's target is the shooting pose the coordinator chose.
      const ffrs::Pose2D goal = fire_mission ? fire_status.shooting_pose : target;
      if (!routes.empty() && routes[0].received)
        std::printf(
            "shooter heading error at the target: %.2f deg, position error %.3f m\n",
            ffrs::fleet::end_heading_error_deg(routes[0].poses, goal.yaw),
            std::hypot(routes[0].poses.back().x - goal.x, routes[0].poses.back().y - goal.y));
      if (!grid) std::printf("map: not received, collisions not checked\n");
      std::optional<ffrs::fleet::FireCheck> fc;
      if (fire_mission) {
        fc = ffrs::fleet::check_fire_mission(fire_status, routes, grid ? &*grid : nullptr,
                                             footprint, cannon_offset, los_margin);
        std::printf(
            "fire check, shooting pose = shooter route's end: %s (%.4f m, %.2f deg)\n",
            fc->shooting_pose && fc->pose_error <= 1e-3 && fc->yaw_error_deg <= 0.5 ? "yes" : "NO",
            fc->pose_error, fc->yaw_error_deg);
        std::printf(
            "fire check, robots' heat zone (r %.1f m): %d route footprints inside, nearest "
            "%.1f m from the centre\n",
            fire_status.robot_zone_radius, fc->robot_zone_poses, fc->robot_zone_clearance);
        std::printf(
            "fire check, hose heat zone (r %.1f m): %d laid hose points inside, nearest %.1f m "
            "from the centre\n",
            fire_status.hose_zone_radius, fc->hose_zone_points, fc->hose_zone_clearance);
        std::printf(
            "fire check, line of sight from the cannon (%.1f, %.1f) to the edge (%.1f, "
            "%.1f): %s\n",
            fc->cannon.x, fc->cannon.y, fc->aim.x, fc->aim.y,
            fc->line_of_sight ? "clear" : "BLOCKED");
        for (const std::string& p : fc->problems) std::printf("fire check FAILED: %s\n", p.c_str());
        ok = ok && fc->passed;
      }
      // Headquarters' hazard zones (the latest set, if any is published): no route in them.
      std::optional<std::vector<ffrs::Zone>> zones;
      if (zones_r > 0)
        ffrs::dds::take_each<ffrs_msgs_msg_dds__HazardZones_>(zones_r, [&](const auto& msg) {
          std::string e;
          if (auto z = ffrs::dds::zones_from_msg(msg, "map", &e)) zones = std::move(z);
        });
      if (zones && !zones->empty() && grid) {
        const ffrs::fleet::ZoneCheck zc =
            ffrs::fleet::check_zones(*zones, routes, *grid, footprint);
        std::printf(
            "hazard zones: %zu, route footprints in them: %d, laid hose points in them: %d%s\n",
            zones->size(), zc.footprint_hits, zc.hose_points,
            zc.error.empty() ? "" : (" (" + zc.error + ")").c_str());
        ok = ok && zc.passed;
      }
      if (!picture.empty()) {
        std::string e;
        if (!grid) {
          std::fprintf(stderr, "ffrs_mission: no map received, no picture\n");
        } else if (ffrs::fleet::write_mission_figure(
                       picture, *grid, routes, goal, footprint, kappa_max,
                       fire_mission ? "fire mission " + id : "mission " + id, &e,
                       fire_mission ? &fire_status : nullptr, fc ? &*fc : nullptr,
                       zones && !zones->empty() ? &*zones : nullptr)) {
          std::printf("picture: %s\n", picture.c_str());
        } else {
          std::fprintf(stderr, "ffrs_mission: picture: %s\n", e.c_str());
        }
      }
      std::printf("checks: %s\n", ok ? "passed" : "FAILED");
      return ok;
    };
    // Statuses already published (transient local: earlier missions, or an earlier attempt with
    // this id) are history, not the answer to this mission: drain them before writing.
    {
      auto quiet_since = std::chrono::steady_clock::now();
      const auto drain_end = quiet_since + std::chrono::milliseconds(300);
      while (std::chrono::steady_clock::now() < drain_end &&
             std::chrono::steady_clock::now() - quiet_since < std::chrono::milliseconds(100)) {
        bool any = false;
        ffrs::dds::take_each<ffrs_msgs_msg_dds__MissionStatus_>(st_r,
                                                                [&](const auto&) { any = true; });
        if (any) quiet_since = std::chrono::steady_clock::now();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    // The coordinators that can answer: if all of them vanish (killed, crashed) before the
    // outcome, the mission is lost and waiting longer cannot help.
    const std::vector<dds_instance_handle_t> coordinators = ffrs::dds::matched_writers(st_r);
    ffrs::dds::check(dds_write(w, &m), "dds_write mission");
    const auto end = t0 + std::chrono::duration<double>(timeout);
    while (std::chrono::steady_clock::now() < end) {
      int final_state = -1;
      ffrs::dds::take_each<ffrs_msgs_msg_dds__MissionStatus_>(st_r, [&](const auto& st) {
        if (final_state >= 0 || !st.mission_id || id != st.mission_id) return;
        if (st.state < 2) return;  // accepted, planning
        final_state = st.state;    // the first final answer is the outcome
        std::printf("mission: %s\nstate: %s\n", id.c_str(), st.state_name);
        if (st.reason && st.reason[0]) std::printf("reason: %s\n", st.reason);
        if (st.pair_id && st.pair_id[0])
          std::printf("pair: %s, revision %u\n", st.pair_id, static_cast<unsigned>(st.revision));
        std::printf(
            "plan time: %.1f ms\nshooter route: %.1f m\nhose robot route: %.1f m\n"
            "rollback: %.1f m\nhose used: %.1f m\n",
            st.plan_ms, st.shooter_length, st.hose_length_route, st.rollback_length, st.hose_used);
        if (!fire_mission) return;
        ffrs::fleet::FireStatus& fs = fire_status;
        fs.center = {st.fire.position.x, st.fire.position.y};
        fs.radius = st.fire.radius;
        fs.heat_release_rate = st.fire.heat_release_rate;
        fs.wind_direction = st.fire.wind_direction;
        fs.wind_speed = st.fire.wind_speed;
        fs.robot_zone_radius = st.robot_zone_radius;
        fs.hose_zone_radius = st.hose_zone_radius;
        fs.time_to_water = st.time_to_water;
        fs.has_shooting_pose = false;
        if (st.has_shooting_pose) {
          std::string e;
          if (auto pose = ffrs::dds::pose_from_msg(st.shooting_pose, &e)) {
            fs.has_shooting_pose = true;
            fs.shooting_pose = *pose;
          } else {
            std::printf("shooting pose: invalid (%s)\n", e.c_str());
          }
        }
        fs.candidates.clear();
        std::vector<int> counts(13, 0);
        for (uint32_t k = 0; k < st.candidates._length; ++k) {
          const auto& c = st.candidates._buffer[k];
          fs.candidates.push_back({{c.x, c.y, c.yaw}, c.verdict});
          ++counts[std::min<int>(c.verdict, 12)];
        }
        if (!st.has_fire) {  // e.g. "already planned and superseded since"
          std::printf("fire: not in this status\n");
          return;
        }
        std::printf(
            "fire: (%.1f, %.1f) r %.1f m, heat release rate %.0f kW%s, wind %.0f deg at "
            "%.1f m/s\n",
            fs.center.x, fs.center.y, fs.radius, fs.heat_release_rate,
            fs.heat_release_rate == 0 ? " (the coordinator's per-area rate)" : "",
            fs.wind_direction * 180.0 / M_PI, fs.wind_speed);
        std::printf("heat zones: robots r %.1f m, hose r %.1f m\n", fs.robot_zone_radius,
                    fs.hose_zone_radius);
        if (fs.has_shooting_pose)
          std::printf("shooting pose: %.2f, %.2f, %.1f deg\ntime to water: %.1f s\n",
                      fs.shooting_pose.x, fs.shooting_pose.y, fs.shooting_pose.yaw * 180.0 / M_PI,
                      fs.time_to_water);
        else
          std::printf("shooting pose: none\n");
        std::string by;
        for (int v = 0; v < 13; ++v)
          if (counts[v] > 0)
            by += (by.empty() ? "" : ", ") + std::to_string(counts[v]) + " " +
                  ffrs::fleet::verdict_name(static_cast<std::uint8_t>(v));
        std::printf("candidates: %zu%s%s%s\n", fs.candidates.size(), by.empty() ? "" : " (",
                    by.c_str(), by.empty() ? "" : ")");
      });
      if (final_state == 2) return report(route_r, map_r) ? 0 : 1;
      if (final_state >= 0) return 1;
      const std::vector<dds_instance_handle_t> now = ffrs::dds::matched_writers(st_r);
      const bool any_left = std::any_of(coordinators.begin(), coordinators.end(), [&](auto h) {
        return std::find(now.begin(), now.end(), h) != now.end();
      });
      if (!coordinators.empty() && !any_left) {
        std::printf(
            "timeout: the coordinator disappeared %.1f s after mission %s, before its "
            "outcome; send it again\n",
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
            id.c_str());
        return 3;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::printf("timeout: no outcome for mission %s\n", id.c_str());
    return 3;
  } catch (const ffrs::dds::DdsError& e) {
    std::fprintf(stderr, "ffrs_mission: DDS error: %s\n", e.what());
    return 1;
  }
}
