// ffrs_echo: prints the planner's statuses and paths as they arrive (a topic watcher).
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>

#include "ffrs_dds/cli_security.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_msgs/msg/PlanStatus.h"
#include "nav_msgs/msg/Path.h"

int main(int argc, char** argv) {
  CLI::App app{"ffrs_echo: print plan statuses and paths"};
  std::string prefix;
  int domain = 0, count = 0;
  double timeout = 0.0;
  ffrs::dds::SecurityConfig security;
  ffrs::dds::add_participant_options(app, &domain, &prefix, &security);
  app.add_option("--count", count, "exit after this many messages (0: never)");
  app.add_option("--timeout", timeout, "exit after this many seconds (0: never)");
  CLI11_PARSE(app, argc, argv);
  ffrs::dds::warn_if_no_config("ffrs_echo");
  try {
    ffrs::dds::Participant p(static_cast<dds_domainid_t>(domain), security);
    const dds_entity_t st = p.reader(&ffrs_msgs_msg_dds__PlanStatus__desc,
                                     ffrs::dds::ros_topic(prefix, ffrs::topics::kPlanStatus.name),
                                     ffrs::topics::kPlanStatus.profile);
    const dds_entity_t pa = p.reader(&nav_msgs_msg_dds__Path__desc,
                                     ffrs::dds::ros_topic(prefix, ffrs::topics::kPlan.name),
                                     ffrs::topics::kPlan.profile);
    const dds_entity_t ws = ffrs::dds::check(dds_create_waitset(p.get()), "waitset");
    const dds_entity_t guard = ffrs::dds::check(dds_create_guardcondition(p.get()), "guard");
    dds_waitset_attach(ws, guard, 0);
    dds_waitset_attach(ws, dds_create_readcondition(st, DDS_ANY_STATE), 1);
    dds_waitset_attach(ws, dds_create_readcondition(pa, DDS_ANY_STATE), 2);
    ffrs::dds::stop_on_signals(guard);
    int seen = 0;
    while (count == 0 || seen < count) {
      if (dds_waitset_wait(ws, nullptr, 0, timeout > 0 ? DDS_SECS(timeout) : DDS_INFINITY) == 0)
        break;  // timed out
      bool stop = false;
      dds_read_guardcondition(guard, &stop);
      if (stop) break;
      void* s[16] = {};
      dds_sample_info_t in[16];
      dds_return_t n = dds_take(st, s, in, 16, 16);
      for (int i = 0; i < n; ++i) {
        if (!in[i].valid_data) continue;
        const auto* m = static_cast<const ffrs_msgs_msg_dds__PlanStatus_*>(s[i]);
        std::printf("status [%s] robot=%s %s (%u) %s | length %.2f m, %u points, %.2f ms\n",
                    m->request_id, m->robot_id, m->status_name, m->status, m->reason, m->length,
                    m->points, m->total_ms);
        ++seen;
      }
      if (n > 0) dds_return_loan(st, s, n);
      n = dds_take(pa, s, in, 16, 16);
      for (int i = 0; i < n; ++i) {
        if (!in[i].valid_data) continue;
        const auto* m = static_cast<const nav_msgs_msg_dds__Path_*>(s[i]);
        const uint32_t k = m->poses._length;
        if (k == 0) {
          std::printf("path: empty\n");
        } else {
          const auto& a = m->poses._buffer[0].pose.position;
          const auto& b = m->poses._buffer[k - 1].pose.position;
          std::printf("path: %u poses in '%s' from (%.2f, %.2f) to (%.2f, %.2f)\n", k,
                      m->header.frame_id, a.x, a.y, b.x, b.y);
        }
        ++seen;
      }
      if (n > 0) dds_return_loan(pa, s, n);
      std::fflush(stdout);
    }
    return 0;
  } catch (const ffrs::dds::DdsError& e) {
    std::fprintf(stderr, "ffrs_echo: DDS error: %s\n", e.what());
    return 1;
  }
}
