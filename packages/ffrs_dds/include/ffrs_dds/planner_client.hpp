/**
 * @file planner_client.hpp
 * @brief What a tool needs to drive planner components over DDS (the benchmark, the load
 *        test): the plan-status reader and the map and plan-request writers, on the topic
 *        table's names under a prefix, matched with the planners before the tool starts.
 */
#pragma once

#include <sys/types.h>

#include <string>

#include "ffrs_dds/dds.hpp"

namespace ffrs::dds {

/// @brief Starts `planner_exe` (an ffrs_planner) on `domain` and `prefix`, with `config` when not
/// empty, its stdout and stderr to `log_path` when not empty (else ours); returns its pid, or -1
/// when it cannot be started.
pid_t spawn_planner(const std::string& planner_exe, const std::string& config, int domain,
                    const std::string& prefix, const std::string& log_path = "");

/// @brief Endpoints of a planner client (entities owned by their participant).
struct PlannerEndpoints {
  dds_entity_t status = 0;   ///< reader of ffrs/plan_status
  dds_entity_t map = 0;      ///< writer of map
  dds_entity_t request = 0;  ///< writer of ffrs/plan_request
};

/// @brief Creates the endpoints on `p` under `prefix` and waits up to `timeout_s` [s] until
/// `planners` planners have matched all three; throws DdsError naming the prefix otherwise.
PlannerEndpoints planner_endpoints(Participant& p, const std::string& prefix, int planners,
                                   double timeout_s);

}  // namespace ffrs::dds
