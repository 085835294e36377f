// ffrs_scenario: plays a scripted scenario (YAML or JSON) over DDS against the running fleet
// coordinator: publishes the map (and its updates: blocked roads), the robots' poses moving
// along their current routes at their speed, and the missions at their times; receives every
// plan set the coordinator publishes and checks each one independently of the coordinator's
// code (footprints on the map in force when it was planned, curvature, spacing, no reverse
// motion, no route across another pair's laid hose, hose bend); prints a summary; writes a
// picture per plan revision. With --bench N it then blocks an active route N times (a map
// update each, one at a time) and measures the time until the new plan arrives.
// Format of the scenario file: docs/fleet.md.

#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ffrs_dds/cli_security.hpp"
#include "ffrs_dds/convert.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_interfaces/topics.hpp"
#include "ffrs_io/map_io.hpp"
#include "ffrs_io/svg_plot.hpp"
#include "ffrs_msgs/msg/Mission.h"
#include "ffrs_msgs/msg/MissionStatus.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "mission_report.hpp"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Path.h"

namespace {

using Clock = std::chrono::steady_clock;
using ffrs::GridMap;
using ffrs::Path;
using ffrs::Point2;
using ffrs::Pose2D;
constexpr double kPi = 3.14159265358979323846;

double secs(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< [m]
};

struct MissionSpec {
  std::string id, pair;
  bool fire = false;
  double fx = 0, fy = 0, fr = 0, hrr = 0, wind_dir = 0, wind_speed = 0;  // [m], [kW], [rad], [m/s]
  Pose2D target{};
  Pose2D source{};
  bool source_heading = false;
};

struct Event {
  double t = 0;  ///< [s] scenario time
  enum Kind { kMission, kBlock, kClear, kDetour } kind = kMission;
  MissionSpec mission;
  std::string block_id;
  std::optional<Rect> rect;  ///< a fixed block
  std::string on_route;      ///< or: a square on this pair's shooter route ...
  double ahead = 20.0;       ///< [m] ahead of the shooter
  double size = 4.0;         ///< [m] side of the square
  std::string robot;         ///< detour: this robot is moved sideways ...
  double offset = 5.0;       ///< [m] ... by this much (left of its heading; negative: right)
};

struct PairSpec {
  std::string id, shooter_id, hose_id;
  Pose2D shooter0{}, hose0{};
  double speed = 1.0;  ///< [m/s] both robots
};

struct Scenario {
  std::string map_file;
  double speed_up = 10.0;  ///< scenario seconds per real second
  double dt = 0.5;         ///< [s] scenario time between pose updates
  double duration = 60.0;  ///< [s] scenario time
  /// Scenario time stands still while a mission sent waits for its outcome (deterministic
  /// scripts whatever the planning time).
  bool pause_while_planning = true;
  double kappa_max = 0.2;
  ffrs::Footprint footprint{};
  std::vector<PairSpec> pairs;
  std::vector<Event> events;
  int expect_planned = -1;   ///< missions planned at the end, at least (-1: not checked)
  int expect_replans = -1;   ///< replans (revision > 1) expected at least
  int expect_rejected = -1;  ///< missions rejected at the end, exactly (-1: not checked)
};

bool fail(std::string* e, const std::string& why) {
  *e = why;
  return false;
}

bool pose_of(const YAML::Node& n, Pose2D* p, bool yaw_optional = false) {
  if (!n.IsSequence() || n.size() < (yaw_optional ? 2u : 3u) || n.size() > 3) return false;
  p->x = n[0].as<double>();
  p->y = n[1].as<double>();
  p->yaw = n.size() == 3 ? n[2].as<double>() * kPi / 180.0 : 0.0;
  return std::isfinite(p->x) && std::isfinite(p->y) && std::isfinite(p->yaw);
}

bool load_scenario(const std::string& file, Scenario* s, std::string* err) {
  try {
    const YAML::Node root = YAML::LoadFile(file);
    const std::filesystem::path dir = std::filesystem::path(file).parent_path();
    if (!root["map"]) return fail(err, "no 'map'");
    std::filesystem::path m(root["map"].as<std::string>());
    s->map_file = (m.is_relative() ? dir / m : m).string();
    if (root["speed_up"]) s->speed_up = root["speed_up"].as<double>();
    if (root["dt"]) s->dt = root["dt"].as<double>();
    if (root["duration"]) s->duration = root["duration"].as<double>();
    if (root["kappa_max"]) s->kappa_max = root["kappa_max"].as<double>();
    if (root["pause_while_planning"])
      s->pause_while_planning = root["pause_while_planning"].as<bool>();
    if (!(s->speed_up > 0 && s->dt > 0 && s->duration > 0))
      return fail(err, "speed_up, dt and duration must be > 0");
    if (!root["pairs"] || !root["pairs"].IsSequence()) return fail(err, "no 'pairs' list");
    for (const YAML::Node& p : root["pairs"]) {
      PairSpec ps;
      ps.id = p["id"].as<std::string>();
      ps.shooter_id = p["shooter"].as<std::string>();
      ps.hose_id = p["hose"].as<std::string>();
      if (!pose_of(p["shooter_pose"], &ps.shooter0) || !pose_of(p["hose_pose"], &ps.hose0))
        return fail(err, "pair " + ps.id + ": shooter_pose and hose_pose are [x, y, yaw_deg]");
      if (p["speed"]) ps.speed = p["speed"].as<double>();
      if (!(ps.speed >= 0)) return fail(err, "pair " + ps.id + ": speed must be >= 0");
      s->pairs.push_back(ps);
    }
    if (root["events"])
      for (const YAML::Node& e : root["events"]) {
        Event ev;
        ev.t = e["t"].as<double>();
        if (const YAML::Node mn = e["mission"]) {
          ev.kind = Event::kMission;
          MissionSpec& ms = ev.mission;
          ms.id = mn["id"].as<std::string>();
          if (mn["pair"]) ms.pair = mn["pair"].as<std::string>();
          if (const YAML::Node f = mn["fire"]) {
            if (!f.IsSequence() || f.size() != 3)
              return fail(err, "mission " + ms.id + ": fire is [x, y, radius]");
            ms.fire = true;
            ms.fx = f[0].as<double>();
            ms.fy = f[1].as<double>();
            ms.fr = f[2].as<double>();
            if (mn["hrr"]) ms.hrr = mn["hrr"].as<double>();
            if (const YAML::Node w = mn["wind"]) {
              ms.wind_dir = w[0].as<double>() * kPi / 180.0;
              ms.wind_speed = w[1].as<double>();
            }
          } else if (!pose_of(mn["target"], &ms.target)) {
            return fail(err, "mission " + ms.id + ": give fire [x, y, r] or target [x, y, yaw]");
          }
          if (!pose_of(mn["source"], &ms.source, true))
            return fail(err, "mission " + ms.id + ": source is [x, y] or [x, y, yaw_deg]");
          ms.source_heading = mn["source"].size() == 3;
        } else if (const YAML::Node b = e["block"]) {
          ev.kind = Event::kBlock;
          ev.block_id = b["id"] ? b["id"].as<std::string>() : "block";
          if (const YAML::Node r = b["rect"]) {
            ev.rect =
                Rect{r[0].as<double>(), r[1].as<double>(), r[2].as<double>(), r[3].as<double>()};
          } else if (b["on_route_of"]) {
            ev.on_route = b["on_route_of"].as<std::string>();
            if (b["ahead"]) ev.ahead = b["ahead"].as<double>();
            if (b["size"]) ev.size = b["size"].as<double>();
          } else {
            return fail(err,
                        "block " + ev.block_id + ": give rect [x0, y0, x1, y1] or on_route_of");
          }
        } else if (const YAML::Node d = e["detour"]) {
          ev.kind = Event::kDetour;
          ev.robot = d["robot"].as<std::string>();
          if (d["offset"]) ev.offset = d["offset"].as<double>();
        } else if (const YAML::Node c = e["clear"]) {
          ev.kind = Event::kClear;
          ev.block_id = c.as<std::string>();
        } else {
          return fail(err,
                      "event at t " + std::to_string(ev.t) + ": mission, block, clear or detour");
        }
        s->events.push_back(std::move(ev));
      }
    std::stable_sort(s->events.begin(), s->events.end(),
                     [](const Event& a, const Event& b) { return a.t < b.t; });
    if (const YAML::Node x = root["expect"]) {
      if (x["planned"]) s->expect_planned = x["planned"].as<int>();
      if (x["replans"]) s->expect_replans = x["replans"].as<int>();
      if (x["rejected"]) s->expect_rejected = x["rejected"].as<int>();
    }
  } catch (const YAML::Exception& e) {
    return fail(err, std::string("YAML: ") + e.what());
  }
  return true;
}

/// Arc lengths of a path.
std::vector<double> arcs(const Path& p) {
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i)
    s[i] = s[i - 1] + std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y);
  return s;
}

/// Pose at arc length s (interpolated position, heading of the segment's start pose).
Pose2D at_s(const Path& p, const std::vector<double>& s_at, double s) {
  if (p.empty()) return {};
  if (s <= 0) return p.front();
  if (s >= s_at.back()) return p.back();
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(s_at.begin(), s_at.end(), s) - s_at.begin()) - 1;
  const double u = (s - s_at[i]) / std::max(1e-12, s_at[i + 1] - s_at[i]);
  return {p[i].x + u * (p[i + 1].x - p[i].x), p[i].y + u * (p[i + 1].y - p[i].y), p[i + 1].yaw};
}

/// Arc length of the point of `p` nearest to `q`.
double project(const Path& p, const std::vector<double>& s_at, const Pose2D& q) {
  double best = 1e300, s = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double dx = p[i + 1].x - p[i].x, dy = p[i + 1].y - p[i].y;
    const double l2 = dx * dx + dy * dy;
    double u = l2 > 0 ? ((q.x - p[i].x) * dx + (q.y - p[i].y) * dy) / l2 : 0;
    u = std::clamp(u, 0.0, 1.0);
    const double d = std::hypot(p[i].x + u * dx - q.x, p[i].y + u * dy - q.y);
    if (d < best) {
      best = d;
      s = s_at[i] + u * (s_at[i + 1] - s_at[i]);
    }
  }
  return s;
}

/// [m] distance from point p to the footprint rectangle at pose q (0 inside).
double footprint_distance(const ffrs::Footprint& f, const Pose2D& q, Point2 p) {
  const double c = std::cos(q.yaw), sn = std::sin(q.yaw);
  const double dx = p.x - q.x, dy = p.y - q.y;
  const double u = c * dx + sn * dy, v = -sn * dx + c * dy;
  const double du = std::max({-f.rear_overhang - u, u - f.front(), 0.0});
  const double dv = std::max(std::abs(v) - 0.5 * f.width, 0.0);
  return std::hypot(du, dv);
}

GridMap with_rects(const GridMap& base, const std::map<std::string, Rect>& rects) {
  std::vector<std::uint8_t> cells = base.cells();
  for (const auto& [id, r] : rects) {
    (void)id;
    for (int j = std::max(0, base.cell_y(r.y0));
         j <= std::min(base.height() - 1, base.cell_y(r.y1)); ++j)
      for (int i = std::max(0, base.cell_x(r.x0));
           i <= std::min(base.width() - 1, base.cell_x(r.x1)); ++i)
        cells[base.index(i, j)] = 1;
  }
  std::string e;
  return *GridMap::create(base.width(), base.height(), base.resolution(), base.origin(),
                          std::move(cells), &e);
}

/// One plan set of a pair as received.
struct PlanSet {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  Path routes[4];  // shooter, hose, rollback, laid_hose
  bool have[4] = {false, false, false, false};
  bool complete() const { return have[0] && have[1] && have[2] && have[3]; }
  bool same_stamp(std::int32_t s, std::uint32_t n) const { return sec == s && nanosec == n; }
  void reset(std::int32_t s, std::uint32_t n) {
    sec = s;
    nanosec = n;
    for (int q = 0; q < 4; ++q) {
      routes[q].clear();
      have[q] = false;
    }
  }
};

struct Robot {
  Pose2D pose{};
  Path route;  ///< the route it follows now
  std::vector<double> s_at;
  double s = 0;
};

struct PairRun {
  PairSpec spec;
  dds_entity_t shooter_pose_w = 0, hose_pose_w = 0;
  dds_entity_t path_r[4] = {0, 0, 0, 0};
  PlanSet incoming;                ///< the set being received
  std::optional<PlanSet> current;  ///< the last complete set
  int sets = 0;                    ///< complete plan sets received
  std::uint32_t revision = 0;      ///< of the last planned status
  std::string mission;             ///< the mission of the last planned status
  Robot shooter, hose;
  std::optional<Clock::time_point> checked_upto;
  bool pending_check = false;  ///< a complete set waits for its status
};

const char* kRouteNames[4] = {"shooter", "hose", "rollback", "laid_hose"};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ffrs_scenario: play a scripted fleet scenario against ffrs_coordinator over DDS"};
  std::string file, out = "out/scenario", prefix;
  int domain = 0, bench = 0;
  double timeout = 30.0;
  bool no_pictures = false, covariance = false;
  app.add_option("scenario", file, "scenario file (YAML or JSON)")->required();
  ffrs::dds::SecurityConfig security;
  ffrs::dds::add_participant_options(app, &domain, &prefix, &security);
  app.add_option("--out", out, "folder for the pictures and the summary");
  app.add_option("--timeout", timeout, "[s] to wait for the coordinator and for each plan");
  app.add_option("--bench", bench, "then block an active route N times and time the replans");
  app.add_flag("--no-pictures", no_pictures, "write no pictures");
  app.add_flag(
      "--pose-with-covariance", covariance,
      "publish the poses as PoseWithCovarianceStamped (fleet.pose_type of the coordinator)");
  CLI11_PARSE(app, argc, argv);

  Scenario sc;
  std::string err;
  if (!load_scenario(file, &sc, &err)) {
    std::fprintf(stderr, "ffrs_scenario: %s: %s\n", file.c_str(), err.c_str());
    return 2;
  }
  auto base_map = ffrs::io::load_map_yaml(sc.map_file, &err);
  if (!base_map) {
    std::fprintf(stderr, "ffrs_scenario: map: %s\n", err.c_str());
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  ffrs::dds::warn_if_no_config("ffrs_scenario");
  using ffrs::dds::ros_topic;
  namespace topics = ffrs::topics;
  int failures = 0;
  auto problem = [&](const std::string& what) {
    ++failures;
    std::printf("CHECK FAILED: %s\n", what.c_str());
  };
  try {
    ffrs::dds::Participant p(static_cast<dds_domainid_t>(domain), security);
    const dds_entity_t map_w = p.writer(&nav_msgs_msg_dds__OccupancyGrid__desc,
                                        ros_topic(prefix, topics::kMap.name), topics::kMap.profile);
    const dds_entity_t mission_w =
        p.writer(&ffrs_msgs_msg_dds__Mission__desc, ros_topic(prefix, topics::kMission.name),
                 topics::kMission.profile);
    const dds_entity_t status_r =
        p.reader(&ffrs_msgs_msg_dds__MissionStatus__desc,
                 ros_topic(prefix, topics::kMissionStatus.name), topics::kMissionStatus.profile);
    std::vector<PairRun> pairs;
    for (const PairSpec& ps : sc.pairs) {
      PairRun r;
      r.spec = ps;
      const dds_topic_descriptor_t* pose_desc =
          covariance ? &geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc
                     : &geometry_msgs_msg_dds__PoseStamped__desc;
      r.shooter_pose_w = p.writer(pose_desc, ros_topic(prefix, ps.shooter_id + "/pose"),
                                  topics::kShooterPose.profile);
      r.hose_pose_w =
          p.writer(pose_desc, ros_topic(prefix, ps.hose_id + "/pose"), topics::kHosePose.profile);
      const std::string names[4] = {ps.shooter_id + "/plan", ps.hose_id + "/plan",
                                    ps.hose_id + "/rollback_plan", ps.hose_id + "/laid_hose"};
      for (int k = 0; k < 4; ++k)
        r.path_r[k] = p.reader(&nav_msgs_msg_dds__Path__desc, ros_topic(prefix, names[k]),
                               topics::kShooterPlan.profile);
      r.shooter.pose = ps.shooter0;
      r.hose.pose = ps.hose0;
      pairs.push_back(std::move(r));
    }
    if (!ffrs::dds::wait_for_readers(mission_w, 1, timeout) ||
        !ffrs::dds::wait_for_writers(status_r, 1, timeout)) {
      std::printf("timeout: no coordinator found\n");
      return 3;
    }
    for (PairRun& r : pairs)
      for (dds_entity_t w : {r.shooter_pose_w, r.hose_pose_w})
        if (!ffrs::dds::wait_for_readers(w, 1, timeout)) {
          std::printf("timeout: the coordinator does not read the poses of pair %s\n",
                      r.spec.id.c_str());
          return 3;
        }

    // Maps as published: (real time, grid), the newest last.
    std::map<std::string, Rect> blocks;
    std::vector<std::pair<Clock::time_point, GridMap>> maps;
    std::vector<std::int8_t> map_storage;
    auto publish_map = [&]() {
      GridMap g = with_rects(*base_map, blocks);
      nav_msgs_msg_dds__OccupancyGrid_ msg;
      const std::string frame = "map";
      ffrs::dds::grid_to_msg(g, frame, &map_storage, &msg);
      ffrs::dds::now(&msg.header.stamp.sec, &msg.header.stamp.nanosec);
      maps.emplace_back(Clock::now(), std::move(g));
      ffrs::dds::check(dds_write(map_w, &msg), "dds_write map");
    };
    auto publish_poses = [&]() {
      for (PairRun& r : pairs) {
        for (const auto& [w, pose] :
             {std::pair{r.shooter_pose_w, r.shooter.pose}, std::pair{r.hose_pose_w, r.hose.pose}}) {
          auto ms = ffrs::dds::pose_stamped_now(pose, "map");
          if (covariance) {
            geometry_msgs_msg_dds__PoseWithCovarianceStamped_ mc{};
            mc.header = ms.header;
            mc.pose.pose = ms.pose;
            ffrs::dds::check(dds_write(w, &mc), "dds_write pose");
          } else {
            ffrs::dds::check(dds_write(w, &ms), "dds_write pose");
          }
        }
      }
    };
    auto send_mission = [&](const MissionSpec& ms) {
      ffrs_msgs_msg_dds__Mission_ m{};
      std::string id = ms.id, pair = ms.pair, none;
      m.mission_id = id.data();
      m.shooter_id = none.data();
      m.hose_id = none.data();
      m.pair_id = pair.data();
      m.target = ffrs::dds::pose_stamped_now(ms.target, "map");
      m.water_source = ffrs::dds::pose_stamped_now(ms.source, "map");
      m.water_source_has_heading = ms.source_heading;
      if (ms.fire) {
        m.has_fire = true;
        m.fire.position.x = ms.fx;
        m.fire.position.y = ms.fy;
        m.fire.radius = ms.fr;
        m.fire.heat_release_rate = ms.hrr;
        m.fire.wind_direction = ms.wind_dir;
        m.fire.wind_speed = ms.wind_speed;
      }
      ffrs::dds::check(dds_write(mission_w, &m), "dds_write mission");
      std::printf("mission %s sent%s%s\n", ms.id.c_str(), ms.pair.empty() ? "" : " to pair ",
                  ms.pair.c_str());
    };

    // Statuses of the missions: last state and reason; fires for the pictures.
    struct MissionSeen {
      std::string state, reason, pair;
      std::optional<Clock::time_point> sent, answered;  ///< real times
      std::uint32_t revision = 0;
      bool has_fire = false;
      Point2 fire{};
      double fire_r = 0;
    };
    std::map<std::string, MissionSeen> seen;
    std::vector<std::string> order;
    int replans = 0, plan_sets = 0, pictures = 0;
    // Latency measurement of the current block: published at, the pairs it affects.
    struct Pending {
      Clock::time_point at;
      std::vector<bool> affected;
      std::vector<int> sets_before;
      std::vector<std::string> missions_before;  ///< a new mission's plan is no republication
      bool done = false;
      double latency = 0;
    };
    std::optional<Pending> pending;
    std::vector<double> latencies;
    int unaffected_republished = 0, no_replan = 0;

    auto check_set = [&](std::size_t k, double plan_ms) {
      PairRun& r = pairs[k];
      const PlanSet& set = *r.current;
      ++plan_sets;
      // The map in force when planning started (stamp - plan time), a delivery margin before.
      const auto received = Clock::now();
      const auto start = received - std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(plan_ms / 1000.0 + 0.02));
      const GridMap* grid = &maps.front().second;
      for (const auto& [t, g] : maps)
        if (t <= start) grid = &g;
      std::string bad;
      for (int q = 0; q < 4; ++q) {
        const bool vehicle = q < 3;
        const auto c =
            ffrs::fleet::check_route(set.routes[q], grid, vehicle ? &sc.footprint : nullptr);
        if (c.collisions > 0)
          bad += std::string(" ") + kRouteNames[q] + ": " + std::to_string(c.collisions) +
                 " collisions;";
        if (c.max_kappa > sc.kappa_max + 1e-9)
          bad += std::string(" ") + kRouteNames[q] + ": curvature " + std::to_string(c.max_kappa) +
                 " 1/m;";
        if (vehicle && c.reverse) bad += std::string(" ") + kRouteNames[q] + ": reverse motion;";
        if (vehicle && c.max_spacing > 1.0 + 1e-9)
          bad += std::string(" ") + kRouteNames[q] + ": spacing " + std::to_string(c.max_spacing) +
                 " m;";
      }
      // No robot route of this pair across another pair's laid hose.
      for (std::size_t o = 0; o < pairs.size(); ++o) {
        if (o == k || !pairs[o].current) continue;
        const Path& hose = pairs[o].current->routes[3];
        double least = 1e300;
        for (int q = 0; q < 3; ++q)
          for (const Pose2D& pose : set.routes[q])
            for (const Pose2D& h : hose)
              least = std::min(least, footprint_distance(sc.footprint, pose, {h.x, h.y}));
        if (least <= 0.0) bad += " crosses the laid hose of pair " + pairs[o].spec.id + ";";
      }
      std::printf("plan set %d of pair %s (mission %s, revision %u): %s\n", r.sets,
                  r.spec.id.c_str(), r.mission.c_str(), r.revision,
                  bad.empty() ? "checks passed" : ("FAILED:" + bad).c_str());
      if (!bad.empty())
        problem("pair " + r.spec.id + " revision " + std::to_string(r.revision) + bad);
      if (no_pictures) return;
      ffrs::io::PlotInput in;
      in.title = "pair " + r.spec.id + ", mission " + r.mission + ", revision " +
                 std::to_string(r.revision);
      in.footprint = sc.footprint;
      in.kappa_max = sc.kappa_max;
      in.curvature_panel = false;
      static const char* kColors[4] = {"#1f77b4", "#2ca02c", "#ff7f0e", "#d62728"};
      for (std::size_t o = 0; o < pairs.size(); ++o) {
        if (!pairs[o].current) continue;
        const bool me = o == k;
        for (int q = 0; q < 4; ++q) {
          if (pairs[o].current->routes[q].size() < 2) continue;
          in.paths.push_back(
              {(me ? "pair " + pairs[o].spec.id + " " : std::string("other pairs' ")) +
                   kRouteNames[q],
               me ? kColors[q] : (q == 3 ? "#e7969c" : "#bbbbbb"), pairs[o].current->routes[q],
               me && q == 0, 10.0});
        }
      }
      for (const auto& [id, m] : seen)
        if (m.has_fire)
          in.circles.push_back(
              {m.fire, std::max(m.fire_r, 0.5), "#b22222", "#ff4500", 0.8, false, 1.5, "fire"});
      for (const auto& [id, b] : blocks) {
        const Point2 c[4] = {{b.x0, b.y0}, {b.x1, b.y0}, {b.x1, b.y1}, {b.x0, b.y1}};
        for (int q = 0; q < 4; ++q)
          in.segments.push_back({c[q], c[(q + 1) % 4], "#6a3d9a", 2.5, false, "blocked road"});
      }
      in.start = r.shooter.pose;
      in.start_label = "shooter now";
      if (!set.routes[0].empty()) in.goal = set.routes[0].back();
      const std::string pic = out + "/" + r.spec.id + "_rev" + std::to_string(r.revision) + "_" +
                              std::to_string(r.sets) + ".svg";
      std::string e;
      if (ffrs::io::write_plan_svg(pic, *grid, in, &e))
        ++pictures;
      else
        std::fprintf(stderr, "ffrs_scenario: picture %s: %s\n", pic.c_str(), e.c_str());
    };

    auto take_all = [&]() {
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        PairRun& r = pairs[k];
        for (int q = 0; q < 4; ++q)
          ffrs::dds::take_each<nav_msgs_msg_dds__Path_>(r.path_r[q], [&](const auto& m) {
            const std::int32_t sec = m.header.stamp.sec;
            const std::uint32_t ns = m.header.stamp.nanosec;
            if (!r.incoming.same_stamp(sec, ns)) {
              r.incoming.reset(sec, ns);
            }
            Path path;
            for (uint32_t i = 0; i < m.poses._length; ++i) {
              std::string e;
              if (auto pose = ffrs::dds::pose_from_msg(m.poses._buffer[i].pose, &e))
                path.push_back(*pose);
            }
            r.incoming.routes[q] = std::move(path);
            r.incoming.have[q] = true;
          });
        if (r.incoming.complete() &&
            !(r.current && r.current->same_stamp(r.incoming.sec, r.incoming.nanosec))) {
          r.current = r.incoming;
          ++r.sets;
          r.pending_check = true;
          // The robots continue on the new routes from where they are.
          r.shooter.route = r.current->routes[0];
          r.shooter.s_at = arcs(r.shooter.route);
          r.shooter.s = project(r.shooter.route, r.shooter.s_at, r.shooter.pose);
          Path hose = r.current->routes[1];
          hose.insert(hose.end(), r.current->routes[2].begin(), r.current->routes[2].end());
          r.hose.route = hose;
          r.hose.s_at = arcs(hose);
          r.hose.s = project(r.current->routes[1], arcs(r.current->routes[1]), r.hose.pose);
          if (pending && !pending->done && k < pending->affected.size()) {
            if (pending->affected[k]) {
              pending->done = true;
              pending->latency = secs(Clock::now() - pending->at);
            }
          }
        }
      }
      ffrs::dds::take_each<ffrs_msgs_msg_dds__MissionStatus_>(status_r, [&](const auto& st) {
        const std::string id = st.mission_id ? st.mission_id : "";
        if (!seen.count(id)) order.push_back(id);
        MissionSeen& m = seen[id];
        m.state = st.state_name ? st.state_name : "";
        if (!m.answered && (m.state == "planned" || m.state == "rejected"))
          m.answered = Clock::now();
        m.reason = st.reason ? st.reason : "";
        m.pair = st.pair_id ? st.pair_id : "";
        if (st.has_fire) {
          m.has_fire = true;
          m.fire = {st.fire.position.x, st.fire.position.y};
          m.fire_r = st.fire.radius;
        }
        const bool progress = m.reason.rfind("under way", 0) == 0;
        if (!progress)
          std::printf("status %s: %s%s%s%s\n", id.c_str(), m.state.c_str(),
                      m.pair.empty() ? "" : (" (pair " + m.pair + ")").c_str(),
                      m.reason.empty() ? "" : ": ", m.reason.substr(0, 300).c_str());
        if (m.state == "rejected" && m.reason.rfind("no replan", 0) == 0) ++no_replan;
        if (m.state != "planned" || progress || m.pair.empty()) return;
        for (std::size_t k = 0; k < pairs.size(); ++k) {
          PairRun& r = pairs[k];
          if (r.spec.id != m.pair) continue;
          if (st.revision > 1 && st.revision != r.revision) ++replans;
          r.revision = st.revision;
          r.mission = id;
          m.revision = st.revision;
          if (r.pending_check && r.current) {
            r.pending_check = false;
            check_set(k, st.plan_ms);
          }
        }
      });
    };

    auto affected_by = [&](const GridMap& g) {
      std::vector<bool> a(pairs.size(), false);
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        const PairRun& r = pairs[k];
        if (!r.current) continue;
        auto rest = [&](const Robot& rb) {
          Path p;
          for (std::size_t i = 0; i < rb.route.size(); ++i)
            if (rb.s_at[i] >= rb.s - 1.0) p.push_back(rb.route[i]);
          return p;
        };
        for (const Path& p : {rest(r.shooter), rest(r.hose)})
          if (ffrs::fleet::check_route(p, &g, &sc.footprint).collisions > 0) a[k] = true;
        for (const Pose2D& h : r.current->routes[3])
          if (g.blocked(g.cell_x(h.x), g.cell_y(h.y))) a[k] = true;
      }
      return a;
    };
    auto start_pending = [&]() {
      Pending pd;
      pd.at = Clock::now();
      pd.affected = affected_by(maps.back().second);
      for (const PairRun& r : pairs) {
        pd.sets_before.push_back(r.sets);
        pd.missions_before.push_back(r.mission);
      }
      pending = pd;
    };
    auto finish_pending = [&](const char* what) {
      if (!pending) return;
      for (std::size_t k = 0; k < pairs.size(); ++k)
        if (!pending->affected[k] && pending->sets_before[k] > 0 &&
            pairs[k].sets > pending->sets_before[k] &&
            pairs[k].mission == pending->missions_before[k]) {
          ++unaffected_republished;
          std::printf("%s: pair %s was not affected but got a new plan\n", what,
                      pairs[k].spec.id.c_str());
        }
      const bool any = std::find(pending->affected.begin(), pending->affected.end(), true) !=
                       pending->affected.end();
      if (any && pending->done) latencies.push_back(pending->latency);
      pending.reset();
    };

    // ---- the scenario
    publish_map();
    publish_poses();
    std::size_t next_event = 0;
    double next_pose = 0.0, t = 0.0;
    std::vector<std::string> sent;
    auto waiting = [&]() {
      for (const std::string& id : sent) {
        const auto it = seen.find(id);
        if (it == seen.end() || it->second.state == "accepted" || it->second.state == "planning")
          return true;
      }
      return false;
    };
    auto last = Clock::now();
    while (true) {
      const auto now = Clock::now();
      if (!(sc.pause_while_planning && waiting())) t += secs(now - last) * sc.speed_up;
      last = now;
      if (t > sc.duration) break;
      while (next_event < sc.events.size() && sc.events[next_event].t <= t) {
        const Event& ev = sc.events[next_event++];
        if (ev.kind == Event::kMission) {
          finish_pending("before the next mission");
          send_mission(ev.mission);
          sent.push_back(ev.mission.id);
          seen[ev.mission.id].sent = Clock::now();
          if (std::find(order.begin(), order.end(), ev.mission.id) == order.end())
            order.push_back(ev.mission.id);
        } else if (ev.kind == Event::kDetour) {
          // The robot leaves its route sideways; it goes on along the next plan it receives.
          finish_pending("before the detour");
          bool found = false;
          for (PairRun& r : pairs)
            for (Robot* rb : {&r.shooter, &r.hose})
              if ((rb == &r.shooter ? r.spec.shooter_id : r.spec.hose_id) == ev.robot) {
                found = true;
                rb->pose.x -= ev.offset * std::sin(rb->pose.yaw);
                rb->pose.y += ev.offset * std::cos(rb->pose.yaw);
                rb->route.clear();  // stands until a new plan arrives
                rb->s_at.clear();
                rb->s = 0;
                std::printf("t %.1f s: %s leaves its route by %.1f m\n", t, ev.robot.c_str(),
                            ev.offset);
              }
          if (!found) problem("detour: no robot " + ev.robot);
          publish_poses();
        } else if (ev.kind == Event::kClear) {
          finish_pending("before the clearing");
          blocks.erase(ev.block_id);
          publish_map();
          std::printf("t %.1f s: %s cleared (map update)\n", t, ev.block_id.c_str());
        } else {
          Rect rc;
          if (ev.rect) {
            rc = *ev.rect;
          } else {
            // A pair id, or a mission id (the pair the coordinator assigned it to).
            const auto it = std::find_if(pairs.begin(), pairs.end(), [&](const PairRun& r) {
              return r.spec.id == ev.on_route || (!r.mission.empty() && r.mission == ev.on_route);
            });
            if (it == pairs.end() || it->shooter.route.empty()) {
              problem("block " + ev.block_id + ": pair " + ev.on_route + " has no route");
              continue;
            }
            const Pose2D c = at_s(it->shooter.route, it->shooter.s_at, it->shooter.s + ev.ahead);
            rc = {c.x - 0.5 * ev.size, c.y - 0.5 * ev.size, c.x + 0.5 * ev.size,
                  c.y + 0.5 * ev.size};
          }
          finish_pending("before the next block");
          blocks[ev.block_id] = rc;
          publish_map();
          start_pending();
          std::printf("t %.1f s: %s blocks (%.1f, %.1f)-(%.1f, %.1f) (map update)\n", t,
                      ev.block_id.c_str(), rc.x0, rc.y0, rc.x1, rc.y1);
        }
      }
      if (t >= next_pose) {
        next_pose += sc.dt;
        for (PairRun& r : pairs) {
          for (Robot* rb : {&r.shooter, &r.hose}) {
            if (rb->route.size() < 2) continue;
            rb->s = std::min(rb->s + r.spec.speed * sc.dt, rb->s_at.back());
            rb->pose = at_s(rb->route, rb->s_at, rb->s);
          }
        }
        publish_poses();
      }
      take_all();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    // Settle: the last plans and statuses.
    const auto settle = Clock::now();
    while (secs(Clock::now() - settle) < 1.0) {
      take_all();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    finish_pending("at the end");
    const std::vector<double> scenario_latencies = latencies;

    // ---- the benchmark: blockages of active routes, one at a time
    std::vector<double> bench_lat;
    int bench_missed = 0, bench_unaffected = 0;
    if (bench > 0) {
      latencies.clear();
      const int before_unaffected = unaffected_republished;
      for (int i = 0; i < bench; ++i) {
        std::vector<std::size_t> active;
        for (std::size_t k = 0; k < pairs.size(); ++k)
          if (pairs[k].current && seen[pairs[k].mission].state == "planned" &&
              pairs[k].shooter.route.size() > 1)
            active.push_back(k);
        if (active.empty()) {
          problem("bench: no active mission left to block");
          break;
        }
        PairRun& r = pairs[active[static_cast<std::size_t>(i) % active.size()]];
        // On the robot route with more of it ahead (the hose robot's includes the rollback).
        const double rest_s = r.shooter.s_at.back() - r.shooter.s;
        const double rest_h = r.hose.s_at.empty() ? 0.0 : r.hose.s_at.back() - r.hose.s;
        const Robot& rb = rest_s >= rest_h ? r.shooter : r.hose;
        const double rest = std::max(rest_s, rest_h);
        if (rest < 16.0) {
          ++bench_missed;
          std::printf("bench %d: pair %s has %.1f m of route left, skipped\n", i + 1,
                      r.spec.id.c_str(), rest);
          continue;
        }
        // Ahead of the robot, at least 10 m from every robot (a block on a robot is no road
        // block: nothing could be replanned).
        double ahead = 6.0 + std::fmod(7.0 * i, rest - 12.0);
        Pose2D c = at_s(rb.route, rb.s_at, rb.s + ahead);
        auto near_robot = [&](const Pose2D& q) {
          for (const PairRun& o : pairs)
            for (const Robot* x : {&o.shooter, &o.hose})
              if (std::hypot(x->pose.x - q.x, x->pose.y - q.y) < 10.0) return true;
          return false;
        };
        while (near_robot(c) && ahead + 3.0 < rest - 4.0) {
          ahead += 3.0;
          c = at_s(rb.route, rb.s_at, rb.s + ahead);
        }
        if (near_robot(c)) {
          ++bench_missed;
          std::printf("bench %d: pair %s: no point of its route ahead away from the robots\n",
                      i + 1, r.spec.id.c_str());
          continue;
        }
        blocks["bench"] = {c.x - 1.5, c.y - 1.5, c.x + 1.5, c.y + 1.5};
        publish_map();
        start_pending();
        const auto t_block = Clock::now();
        while (!pending->done && secs(Clock::now() - t_block) < timeout) {
          take_all();
          std::this_thread::sleep_for(std::chrono::microseconds(500));
        }
        if (!pending->done) ++bench_missed;
        // Give the other pairs the chance to be (wrongly) republished, then clear the block.
        const auto t_wait = Clock::now();
        while (secs(Clock::now() - t_wait) < 0.3) {
          take_all();
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        std::printf(
            "bench %d: pair %s blocked %.1f m ahead: %s\n", i + 1, r.spec.id.c_str(), ahead,
            pending->done
                ? ("new plan after " + std::to_string(pending->latency * 1000) + " ms").c_str()
                : "no new plan");
        finish_pending("bench");
        blocks.erase("bench");
        publish_map();
        const auto t_clear = Clock::now();
        while (secs(Clock::now() - t_clear) < 0.3) {
          take_all();
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
      }
      bench_lat = latencies;
      bench_unaffected = unaffected_republished - before_unaffected;
    }

    // ---- final consistency: no current route crosses another pair's current laid hose
    int final_crossings = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k)
      for (std::size_t o = 0; o < pairs.size(); ++o) {
        if (o == k || !pairs[k].current || !pairs[o].current) continue;
        if (seen[pairs[k].mission].state != "planned" || seen[pairs[o].mission].state != "planned")
          continue;
        for (int q = 0; q < 3; ++q)
          for (const Pose2D& pose : pairs[k].current->routes[q])
            for (const Pose2D& h : pairs[o].current->routes[3])
              if (footprint_distance(sc.footprint, pose, {h.x, h.y}) <= 0.0) ++final_crossings;
      }
    if (final_crossings > 0)
      problem("at the end " + std::to_string(final_crossings) +
              " route poses cross another pair's laid hose");

    // ---- summary
    std::printf("\nsummary\n");
    std::printf("%-12s %-10s %-9s %9s  %s\n", "mission", "state", "pair", "answer", "reason");
    int planned = 0, rejected = 0;
    for (const std::string& id : order) {
      const MissionSeen& m = seen[id];
      planned += m.state == "planned";
      rejected += m.state == "rejected";
      char answer[32] = "-";
      if (m.sent && m.answered)
        std::snprintf(answer, sizeof answer, "%.0f ms", secs(*m.answered - *m.sent) * 1000);
      std::printf("%-12s %-10s %-9s %9s  %s\n", id.c_str(), m.state.c_str(),
                  m.pair.empty() ? "-" : m.pair.c_str(), answer, m.reason.substr(0, 160).c_str());
    }
    // The last plan set of every pair, as CSV (seq,x,y,yaw), for comparisons after the run.
    for (const PairRun& r : pairs) {
      if (!r.current) continue;
      const std::string dir = out + "/final/" + r.spec.id;
      std::filesystem::create_directories(dir, ec);
      for (int q = 0; q < 4; ++q) {
        std::ofstream f(dir + "/" + kRouteNames[q] + ".csv");
        f << "seq,x,y,yaw\n";
        char line[128];
        for (std::size_t i = 0; i < r.current->routes[q].size(); ++i) {
          const Pose2D& v = r.current->routes[q][i];
          std::snprintf(line, sizeof line, "%zu,%.6f,%.6f,%.9f\n", i, v.x, v.y, v.yaw);
          f << line;
        }
      }
      std::printf("final plan of pair %s: mission %s, revision %u (%s)\n", r.spec.id.c_str(),
                  r.mission.c_str(), r.revision, dir.c_str());
    }
    std::printf("plan sets received: %d (%d replans), all checked; pictures: %d in %s\n", plan_sets,
                replans, pictures, out.c_str());
    std::printf("blocks in the scenario: new plan of the affected pair after %s\n",
                scenario_latencies.empty()
                    ? "- (none measured)"
                    : (std::to_string(static_cast<int>(quantile(scenario_latencies, 1.0) * 1000)) +
                       " ms at most")
                          .c_str());
    std::printf("unaffected pairs republished after a block: %d; no replan: %d\n",
                unaffected_republished - bench_unaffected, no_replan);
    if (bench > 0) {
      std::printf(
          "bench: %d blockages, %zu replans timed, missed %d: p50 %.1f ms, p99 %.1f ms, max %.1f "
          "ms; unaffected pairs republished: %d\n",
          bench, bench_lat.size(), bench_missed, quantile(bench_lat, 0.5) * 1000,
          quantile(bench_lat, 0.99) * 1000, quantile(bench_lat, 1.0) * 1000, bench_unaffected);
    }
    if (unaffected_republished > 0)
      problem(std::to_string(unaffected_republished) +
              " plans republished for pairs a block did not affect");
    if (sc.expect_planned >= 0 && planned < sc.expect_planned)
      problem("expected at least " + std::to_string(sc.expect_planned) + " planned missions, got " +
              std::to_string(planned));
    if (sc.expect_rejected >= 0 && rejected != sc.expect_rejected)
      problem("expected " + std::to_string(sc.expect_rejected) + " rejected missions, got " +
              std::to_string(rejected));
    if (sc.expect_replans >= 0 && replans < sc.expect_replans)
      problem("expected at least " + std::to_string(sc.expect_replans) + " replans, got " +
              std::to_string(replans));
  } catch (const ffrs::dds::DdsError& e) {
    std::fprintf(stderr, "ffrs_scenario: DDS error: %s\n", e.what());
    return 1;
  }
  std::printf("checks: %s\n", failures == 0 ? "passed" : "FAILED");
  return failures == 0 ? 0 : 1;
}
