#include "ffrs_dds/planner_client.hpp"

#include <fcntl.h>
#include <spawn.h>

#include <vector>

#include "ffrs_interfaces/topics.hpp"
#include "ffrs_msgs/msg/PlanRequest.h"
#include "ffrs_msgs/msg/PlanStatus.h"
#include "nav_msgs/msg/OccupancyGrid.h"

extern char** environ;

namespace ffrs::dds {

pid_t spawn_planner(const std::string& planner_exe, const std::string& config, int domain,
                    const std::string& prefix, const std::string& log_path) {
  std::vector<std::string> args = {planner_exe, "--domain", std::to_string(domain), "--prefix",
                                   prefix};
  if (!config.empty()) args.insert(args.begin() + 1, {"--config", config});
  std::vector<char*> av;
  for (auto& a : args) av.push_back(a.data());
  av.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!log_path.empty()) {
    posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
  }
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, planner_exe.c_str(), &fa, nullptr, av.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

PlannerEndpoints planner_endpoints(Participant& p, const std::string& prefix, int planners,
                                   double timeout_s) {
  namespace t = ffrs::topics;
  PlannerEndpoints e;
  e.status = p.reader(&ffrs_msgs_msg_dds__PlanStatus__desc, ros_topic(prefix, t::kPlanStatus.name),
                      t::kPlanStatus.profile);
  e.map = p.writer(&nav_msgs_msg_dds__OccupancyGrid__desc, ros_topic(prefix, t::kMap.name),
                   t::kMap.profile);
  e.request = p.writer(&ffrs_msgs_msg_dds__PlanRequest__desc,
                       ros_topic(prefix, t::kPlanRequest.name), t::kPlanRequest.profile);
  if (!wait_for_writers(e.status, planners, timeout_s) ||
      !wait_for_readers(e.request, planners, timeout_s) ||
      !wait_for_readers(e.map, planners, timeout_s))
    throw DdsError("the planner did not come up on prefix '" + prefix + "' within " +
                   std::to_string(timeout_s) + " s");
  return e;
}

}  // namespace ffrs::dds
