// ffrs_dds_bench: end-to-end figures of the planner component over DDS on loopback. Starts an
// ffrs_planner process, publishes the problem's map, sends the problem's queries one after the
// other as plan requests and measures: request written -> status received (and path received)
// against the core's own planning time, requests answered, and the planner's resident memory.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "ffrs_dds/convert.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_dds/planner_client.hpp"
#include "ffrs_io/map_io.hpp"
#include "ffrs_io/problem_io.hpp"
#include "ffrs_io/proc_status.hpp"
#include "ffrs_msgs/msg/PlanRequest.h"
#include "ffrs_msgs/msg/PlanStatus.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Path.h"

extern char** environ;

namespace {

double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ffrs_dds_bench: planner component latency, losses and memory over DDS"};
  std::string planner_exe, problem_path, config;
  int count = 1000, domain = 77;
  app.add_option("--planner", planner_exe, "ffrs_planner executable")->required();
  app.add_option("--problem", problem_path, "problem.yaml (bench README format)")->required();
  app.add_option("--config", config, "planner config YAML");
  app.add_option("--count", count, "requests to send (cycling through the queries)");
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  CLI11_PARSE(app, argc, argv);
  ffrs::dds::warn_if_no_config("ffrs_dds_bench");
  std::string err;
  auto problem = ffrs::io::load_problem(problem_path, &err);
  if (!problem) {
    std::fprintf(stderr, "ffrs_dds_bench: %s\n", err.c_str());
    return 2;
  }
  auto grid = ffrs::io::load_map_yaml(problem->map_yaml, &err);
  if (!grid) {
    std::fprintf(stderr, "ffrs_dds_bench: %s\n", err.c_str());
    return 2;
  }
  const std::string prefix = "bench" + std::to_string(getpid()) + "/";
  const pid_t pid = ffrs::dds::spawn_planner(planner_exe, config, domain, prefix);
  if (pid < 0) {
    std::fprintf(stderr, "ffrs_dds_bench: cannot start %s\n", planner_exe.c_str());
    return 2;
  }
  int rc = 0;
  try {
    using ffrs::dds::ros_topic;
    ffrs::dds::Participant p(static_cast<dds_domainid_t>(domain));
    const dds_entity_t path_r =
        p.reader(&nav_msgs_msg_dds__Path__desc, ros_topic(prefix, ffrs::topics::kPlan.name),
                 ffrs::topics::kPlan.profile);
    const ffrs::dds::PlannerEndpoints planner = ffrs::dds::planner_endpoints(p, prefix, 1, 20);
    const dds_entity_t st_r = planner.status, map_w = planner.map, req_w = planner.request;
    std::vector<std::int8_t> storage;
    nav_msgs_msg_dds__OccupancyGrid_ m;
    const std::string frame = "map";  // the message points into it
    ffrs::dds::grid_to_msg(*grid, frame, &storage, &m);
    ffrs::dds::check(dds_write(map_w, &m), "dds_write map");
    const dds_entity_t ws = dds_create_waitset(p.get());
    dds_waitset_attach(ws, dds_create_readcondition(st_r, DDS_ANY_STATE), 0);
    // Wait for the map to be accepted.
    auto wait_for = [&](const std::string& id, ffrs_msgs_msg_dds__PlanStatus_* out,
                        std::string* name, double timeout_s) {
      const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
      while (std::chrono::steady_clock::now() < end) {
        dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(100));
        void* s[16] = {nullptr};
        dds_sample_info_t in[16];
        const dds_return_t n = dds_take(st_r, s, in, 16, 16);
        bool found = false;
        for (int i = 0; i < n; ++i) {
          const auto* sm = static_cast<const ffrs_msgs_msg_dds__PlanStatus_*>(s[i]);
          if (in[i].valid_data && sm->request_id && id == sm->request_id) {
            *out = *sm;
            *name = sm->status_name;
            out->request_id = out->robot_id = out->status_name = out->reason = nullptr;
            found = true;
          }
        }
        if (n > 0) dds_return_loan(st_r, s, n);
        if (found) return true;
      }
      return false;
    };
    ffrs_msgs_msg_dds__PlanStatus_ st{};
    std::string name;
    if (!wait_for("map", &st, &name, 20) || name != "accepted")
      throw ffrs::dds::DdsError("map not accepted: " + name);
    std::vector<double> e2e, core, overhead, path_lat;
    int answered = 0, ok = 0, lost = 0;
    std::map<std::string, int> by_status;
    const auto& qs = problem->queries;
    for (int k = 0; k < count; ++k) {
      const auto& q = qs[k % qs.size()];
      const std::string id = "b" + std::to_string(k);
      ffrs_msgs_msg_dds__PlanRequest_ r{};
      r.request_id = const_cast<char*>(id.c_str());
      r.robot_id = const_cast<char*>("");
      r.smoother = const_cast<char*>("");
      r.has_start = true;
      r.start.header.frame_id = r.goal.header.frame_id = const_cast<char*>("map");
      r.start.pose = ffrs::dds::pose_to_msg(q.start);
      r.goal.pose = ffrs::dds::pose_to_msg(q.goal);
      const auto t0 = std::chrono::steady_clock::now();
      ffrs::dds::check(dds_write(req_w, &r), "dds_write plan_request");
      if (!wait_for(id, &st, &name, 30)) {
        ++lost;
        continue;
      }
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      ++answered;
      by_status[name]++;
      e2e.push_back(ms);
      core.push_back(st.total_ms);
      overhead.push_back(ms - st.total_ms);
      if (name == "ok") {
        ++ok;
        // The path (written before the status) must be there too.
        bool got = false;
        for (int t = 0; t < 1000 && !got; ++t) {
          void* s[4] = {nullptr};
          dds_sample_info_t in[4];
          const dds_return_t n = dds_take(path_r, s, in, 4, 4);
          for (int i = 0; i < n; ++i) {
            const auto* pm = static_cast<const nav_msgs_msg_dds__Path_*>(s[i]);
            const uint32_t len = pm->poses._length;
            if (in[i].valid_data && len > 0 &&
                std::hypot(pm->poses._buffer[len - 1].pose.position.x - q.goal.x,
                           pm->poses._buffer[len - 1].pose.position.y - q.goal.y) < 1e-6)
              got = true;
          }
          if (n > 0) dds_return_loan(path_r, s, n);
          if (!got) std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        if (got)
          path_lat.push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count());
        else
          ++lost;
      }
    }
    std::printf("requests %d, answered %d, ok %d, lost (no status or no path) %d\n", count,
                answered, ok, lost);
    for (const auto& [k, v] : by_status) std::printf("  %s: %d\n", k.c_str(), v);
    std::printf("request -> status [ms]: p50 %.2f p90 %.2f p99 %.2f max %.2f\n", pct(e2e, 0.5),
                pct(e2e, 0.9), pct(e2e, 0.99), pct(e2e, 1.0));
    std::printf("core planning time [ms]: p50 %.2f p90 %.2f p99 %.2f\n", pct(core, 0.5),
                pct(core, 0.9), pct(core, 0.99));
    std::printf("overhead (status latency - core time) [ms]: p50 %.2f p90 %.2f p99 %.2f max %.2f\n",
                pct(overhead, 0.5), pct(overhead, 0.9), pct(overhead, 0.99), pct(overhead, 1.0));
    std::printf("request -> path received [ms]: p50 %.2f p99 %.2f\n", pct(path_lat, 0.5),
                pct(path_lat, 0.99));
    std::printf("planner memory: VmRSS %.1f MiB, VmHWM (peak) %.1f MiB\n",
                ffrs::io::proc_status_mib(pid, "VmRSS:"), ffrs::io::proc_status_mib(pid, "VmHWM:"));
    rc = lost == 0 ? 0 : 1;
  } catch (const ffrs::dds::DdsError& e) {
    std::fprintf(stderr, "ffrs_dds_bench: %s\n", e.what());
    rc = 1;
  }
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  return rc;
}
