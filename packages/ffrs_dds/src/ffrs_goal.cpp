// ffrs_goal: injects a goal or a plan request, waits for the planner's status and prints it
// (status, reason, length, time). Exit code 0 for ok, 1 for any other status, 3 on timeout: no
// status within --timeout, or every planner that was matched when the request was written has
// disappeared (killed, crashed) before answering, so the request is lost.
// Before sending, it waits (--map-wait, default 10 s) until the planner reports that it has a
// map: its status "map accepted" (transient local, so a planner that took the map before this
// tool started is seen too) or an answer that needs a map; then it sends in any case.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>
#include <tuple>
#include <vector>

#include "ffrs_dds/cli_security.hpp"
#include "ffrs_dds/convert.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_dds/planner_node.hpp"
#include "ffrs_io/pose_text.hpp"
#include "ffrs_msgs/msg/PlanRequest.h"
#include "ffrs_msgs/msg/PlanStatus.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "nav_msgs/msg/Path.h"

namespace {

/// Instance handles of the writers matched by `reader` now.
/// True when a planner's status shows that it holds a map: the map's acceptance, or an answer
/// that only a planner with a map gives (ok and the search outcomes).
bool shows_map(const ffrs_msgs_msg_dds__PlanStatus_& st) {
  using ffrs::dds::StatusCode;
  const auto c = static_cast<StatusCode>(st.status);
  if (c == StatusCode::kAccepted) return st.request_id && std::string(st.request_id) == "map";
  return c == StatusCode::kOk || c == StatusCode::kNoPath || c == StatusCode::kTimeout ||
         c == StatusCode::kStartOutsideMap || c == StatusCode::kGoalOutsideMap ||
         c == StatusCode::kStartInCollision || c == StatusCode::kGoalInCollision ||
         c == StatusCode::kInvalidPath;
}

/// Waits up to `seconds` for a status of `status_r` that shows a map; true when one came.
bool wait_for_map(dds_entity_t participant, dds_entity_t status_r, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  const dds_entity_t ws = ffrs::dds::check(dds_create_waitset(participant), "waitset");
  const dds_entity_t rc = ffrs::dds::check(
      dds_create_readcondition(
          status_r, DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ANY_INSTANCE_STATE),
      "readcondition");
  dds_waitset_attach(ws, rc, 0);
  bool seen = false;
  while (!seen) {
    const double left =
        std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    if (left <= 0) break;
    dds_waitset_wait(ws, nullptr, 0, DDS_SECS(std::min(0.2, left)));
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    // read, not take: the statuses stay for the answer loop (it skips other request ids)
    const dds_return_t n = dds_read(rc, samples, infos, 16, 16);
    for (int i = 0; i < n && !seen; ++i)
      seen = infos[i].valid_data &&
             shows_map(*static_cast<const ffrs_msgs_msg_dds__PlanStatus_*>(samples[i]));
    if (n > 0) dds_return_loan(rc, samples, n);
  }
  dds_delete(ws);
  dds_delete(rc);
  return seen;
}

/// The timeout outcome: printed like a status so that callers parse one format.
int print_timeout(const std::string& request_id, const std::string& reason) {
  std::printf("request: %s\nstatus: timeout\nreason: %s\n", request_id.c_str(), reason.c_str());
  return 3;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ffrs_goal: send a goal to the ffrs planner and wait for its status"};
  double x = 0, y = 0, yaw_deg = 0, timeout = 20.0, time_budget = 0.0, map_wait = 10.0;
  std::string start_s, robot_pose_s, robot, prefix, id, smoother, frame = "map", path_out;
  int domain = 0;
  bool goal_pose = false;
  app.add_option("--x", x, "goal x [m]")->required();
  app.add_option("--y", y, "goal y [m]")->required();
  app.add_option("--yaw", yaw_deg, "goal yaw [deg]")->required();
  app.add_option("--start", start_s, "explicit start x,y,yaw_deg (else the robot's pose)");
  app.add_option("--robot-pose", robot_pose_s,
                 "first publish this robot pose x,y,yaw_deg on rt/initialpose");
  app.add_option("--robot", robot, "robot id (default: the planner's robot)");
  app.add_option("--id", id, "request id (default: generated)");
  app.add_option("--smoother", smoother,
                 "original | original_wk1 | proposed (default: the planner's)");
  app.add_option("--time-budget", time_budget, "search time budget [s] (0: the planner's)");
  app.add_flag("--goal-pose", goal_pose, "publish on rt/goal_pose as rviz2 does");
  ffrs::dds::SecurityConfig security;
  ffrs::dds::add_participant_options(app, &domain, &prefix, &security);
  app.add_option("--frame", frame, "frame_id of the poses");
  app.add_option("--timeout", timeout, "seconds to wait for the status");
  app.add_option("--path-out", path_out, "write the received path as CSV (seq,x,y,yaw)");
  app.add_option("--map-wait", map_wait,
                 "seconds to wait until the planner reports a map before sending (0: send at "
                 "once; the planner itself holds an early request for its dds.map_wait)")
      ->check(CLI::Range(0.0, 600.0));
  int planners = 1;
  app.add_option("--planners", planners,
                 "planner instances that share the site (serve.shard): wait until this many "
                 "read plan requests before sending, so the one serving the robot has matched")
      ->check(CLI::Range(1, 64));
  CLI11_PARSE(app, argc, argv);
  const ffrs::Pose2D goal{x, y, yaw_deg * ffrs::kPi / 180.0};
  ffrs::Pose2D start{}, robot_pose{};
  std::string perr;
  for (auto [text, out, name] : {std::tuple{&start_s, &start, "--start"},
                                 std::tuple{&robot_pose_s, &robot_pose, "--robot-pose"}}) {
    if (text->empty()) continue;
    const auto pose = ffrs::io::parse_pose_deg(*text, &perr);
    if (!pose) {
      std::fprintf(stderr, "ffrs_goal: %s %s\n", name, perr.c_str());
      return 2;
    }
    *out = *pose;
  }
  if (goal_pose && !start_s.empty()) {
    std::fprintf(stderr, "ffrs_goal: --goal-pose carries no start; use --robot-pose\n");
    return 2;
  }
  ffrs::dds::warn_if_no_config("ffrs_goal");
  using ffrs::dds::ros_topic;
  try {
    ffrs::dds::Participant p(static_cast<dds_domainid_t>(domain), security);
    const dds_entity_t status_r = p.reader(&ffrs_msgs_msg_dds__PlanStatus__desc,
                                           ros_topic(prefix, ffrs::topics::kPlanStatus.name),
                                           ffrs::topics::kPlanStatus.profile);
    const dds_entity_t path_r =
        p.reader(&nav_msgs_msg_dds__Path__desc, ros_topic(prefix, ffrs::topics::kPlan.name),
                 ffrs::topics::kPlan.profile);
    if (!ffrs::dds::wait_for_writers(status_r, 1, timeout)) {
      return print_timeout(
          id, "no planner found on " + ros_topic(prefix, ffrs::topics::kPlanStatus.name));
    }
    if (map_wait > 0 && !wait_for_map(p.get(), status_r, std::min(map_wait, timeout))) {
      std::fprintf(stderr,
                   "ffrs_goal: the planner reported no map within %.1f s; sending the request "
                   "anyway\n",
                   std::min(map_wait, timeout));
    }
    if (!robot_pose_s.empty()) {
      const dds_entity_t w = p.writer(&geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc,
                                      ros_topic(prefix, ffrs::topics::kInitialPose.name),
                                      ffrs::topics::kInitialPose.profile);
      if (!ffrs::dds::wait_for_readers(w, 1, timeout)) {
        return print_timeout(id,
                             "nobody reads " + ros_topic(prefix, ffrs::topics::kInitialPose.name));
      }
      geometry_msgs_msg_dds__PoseWithCovarianceStamped_ m{};
      const auto ps = ffrs::dds::pose_stamped_now(robot_pose, frame.c_str());
      m.header = ps.header;
      m.pose.pose = ps.pose;
      ffrs::dds::check(dds_write(w, &m), "dds_write initialpose");
      // The pose must be in the planner before the goal that depends on it.
      ffrs::dds::check(dds_wait_for_acks(w, DDS_SECS(timeout)), "dds_wait_for_acks initialpose");
    }
    std::string request_id = id;
    if (goal_pose) {
      const dds_entity_t w = p.writer(&geometry_msgs_msg_dds__PoseStamped__desc,
                                      ros_topic(prefix, ffrs::topics::kGoalPose.name),
                                      ffrs::topics::kGoalPose.profile);
      if (!ffrs::dds::wait_for_readers(w, 1, timeout)) {
        return print_timeout(id, "nobody reads " + ros_topic(prefix, ffrs::topics::kGoalPose.name));
      }
      auto m = ffrs::dds::pose_stamped_now(goal, frame.c_str());
      char buf[64];
      std::snprintf(buf, sizeof buf, "goal_pose/%d.%09u", m.header.stamp.sec,
                    m.header.stamp.nanosec);
      request_id = buf;
      ffrs::dds::check(dds_write(w, &m), "dds_write goal_pose");
    } else {
      const dds_entity_t w = p.writer(&ffrs_msgs_msg_dds__PlanRequest__desc,
                                      ros_topic(prefix, ffrs::topics::kPlanRequest.name),
                                      ffrs::topics::kPlanRequest.profile);
      if (!ffrs::dds::wait_for_readers(w, planners, timeout)) {
        return print_timeout(id,
                             "nobody reads " + ros_topic(prefix, ffrs::topics::kPlanRequest.name));
      }
      if (request_id.empty()) {
        int32_t s;
        uint32_t ns;
        ffrs::dds::now(&s, &ns);
        request_id = "ffrs_goal/" + std::to_string(s) + "." + std::to_string(ns);
      }
      ffrs_msgs_msg_dds__PlanRequest_ m{};
      m.request_id = const_cast<char*>(request_id.c_str());
      m.robot_id = const_cast<char*>(robot.c_str());
      m.has_start = !start_s.empty();
      m.start = ffrs::dds::pose_stamped_now(start, frame.c_str());
      m.goal = ffrs::dds::pose_stamped_now(goal, frame.c_str());
      m.smoother = const_cast<char*>(smoother.c_str());
      m.time_budget = time_budget;
      ffrs::dds::check(dds_write(w, &m), "dds_write plan_request");
    }
    // The planners that can answer this request: if all of them disappear (their DDS lease
    // expires when a process is killed), the request is lost; a planner started later never
    // saw it (the request topic is volatile).
    const std::vector<dds_instance_handle_t> planners = ffrs::dds::matched_writers(status_r);
    // Wait for the status of this request.
    const auto t0 = std::chrono::steady_clock::now();
    const auto end = t0 + std::chrono::duration<double>(timeout);
    const dds_entity_t ws = ffrs::dds::check(dds_create_waitset(p.get()), "waitset");
    const dds_entity_t rc =
        ffrs::dds::check(dds_create_readcondition(status_r, DDS_ANY_STATE), "rc");
    dds_waitset_attach(ws, rc, 0);
    while (std::chrono::steady_clock::now() < end) {
      const double left =
          std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
      dds_waitset_wait(ws, nullptr, 0, DDS_SECS(std::min(0.2, std::max(0.0, left))));
      void* samples[16] = {};
      dds_sample_info_t infos[16];
      const dds_return_t n = dds_take(status_r, samples, infos, 16, 16);
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const auto* st = static_cast<const ffrs_msgs_msg_dds__PlanStatus_*>(samples[i]);
        if (!st->request_id || request_id != st->request_id) continue;
        const double wait_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        std::printf("request: %s\nstatus: %s\n", request_id.c_str(), st->status_name);
        if (st->reason && st->reason[0]) std::printf("reason: %s\n", st->reason);
        std::printf("length: %.2f m\npoints: %u\nmax curvature: %.4f 1/m\n", st->length, st->points,
                    st->max_curvature);
        std::printf("time: planner %.2f ms (search %.2f ms), goal to status %.2f ms\n",
                    st->total_ms, st->search_ms, wait_ms);
        const bool ok = st->status == 0;
        dds_return_loan(status_r, samples, n);
        if (ok) {
          // The path was written just before the status; the path reader may also hold an
          // older plan (transient local): wait for the one that ends at this goal.
          bool got = false;
          for (int k = 0; k < 400 && !got; ++k) {
            void* ps[4] = {};
            dds_sample_info_t pinfo[4];
            const dds_return_t np = dds_take(path_r, ps, pinfo, 4, 4);
            for (int q = 0; q < np && !got; ++q) {
              if (!pinfo[q].valid_data) continue;
              const auto* path = static_cast<const nav_msgs_msg_dds__Path_*>(ps[q]);
              if (path->poses._length == 0) continue;
              const auto& last = path->poses._buffer[path->poses._length - 1].pose.position;
              if (std::hypot(last.x - goal.x, last.y - goal.y) > 1e-3) continue;
              got = true;
              std::printf("path: %u poses, ends at (%.3f, %.3f)\n", path->poses._length, last.x,
                          last.y);
              if (!path_out.empty()) {
                std::ofstream f(path_out);
                f << "seq,x,y,yaw\n";
                for (uint32_t j = 0; j < path->poses._length; ++j) {
                  std::string e;
                  const auto pose = ffrs::dds::pose_from_msg(path->poses._buffer[j].pose, &e);
                  char line[128];
                  std::snprintf(line, sizeof line, "%u,%.6f,%.6f,%.9f\n", j, pose ? pose->x : NAN,
                                pose ? pose->y : NAN, pose ? pose->yaw : NAN);
                  f << line;
                }
              }
            }
            if (np > 0) dds_return_loan(path_r, ps, np);
            if (!got) std::this_thread::sleep_for(std::chrono::milliseconds(5));
          }
          if (!got) std::printf("path: not received\n");
          return got ? 0 : 1;
        }
        return 1;
      }
      if (n > 0) dds_return_loan(status_r, samples, n);
      const std::vector<dds_instance_handle_t> now_matched = ffrs::dds::matched_writers(status_r);
      const bool any_left = std::any_of(planners.begin(), planners.end(), [&](auto h) {
        return std::find(now_matched.begin(), now_matched.end(), h) != now_matched.end();
      });
      if (!planners.empty() && !any_left) {
        char why[160];
        std::snprintf(why, sizeof why,
                      "the planner disappeared %.1f s after the request, before answering; "
                      "the request is lost",
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        return print_timeout(request_id, why);
      }
    }
    char why[96];
    std::snprintf(why, sizeof why, "no status within %.1f s", timeout);
    return print_timeout(request_id, why);
  } catch (const ffrs::dds::DdsError& e) {
    std::fprintf(stderr, "ffrs_goal: DDS error: %s\n", e.what());
    return 1;
  }
}
