/**
 * @file client.hpp
 * @brief The ffrs_fastdds_client command: options and the request/answer exchange with the
 * planner over Fast DDS, with ROS 2 topic and type names.
 */
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "ffrs_core/types.hpp"

namespace ffrs::fastdds_client {

/// Exit codes of the command.
enum ExitCode : int {
  kExitOk = 0,          ///< status ok and a path received
  kExitPlanFailed = 1,  ///< any other status (or ok without a path)
  kExitUsage = 2,       ///< bad arguments, unreadable map, DDS set-up failure
  kExitTimeout = 3,     ///< no matching status within the timeout
};

/// @brief Command-line options.
struct ClientOptions {
  std::string map_yaml;          ///< --map: map_server YAML file
  ffrs::Pose2D start;            ///< --start x,y,yaw_deg (yaw stored in rad)
  ffrs::Pose2D goal;             ///< --goal x,y,yaw_deg (yaw stored in rad)
  int domain = 0;                ///< --domain: DDS domain id
  std::string prefix;            ///< --prefix: inserted after "rt/" in every topic name
  double timeout_s = 20.0;       ///< --timeout: overall deadline [s]
  std::string request_id;        ///< --request-id; empty: generated
  std::string robot_id;          ///< --robot-id (PlanRequest only)
  std::string smoother;          ///< --smoother (PlanRequest only)
  double time_budget_s = 0.0;    ///< --time-budget [s] (PlanRequest only)
  bool use_goal_pose = false;    ///< --use-goal-pose: initialpose + goal_pose instead
  std::string path_out;          ///< --path-out: CSV seq,x,y,yaw of the received path
  bool help = false;             ///< --help
};

/// Usage text (also documents the loopback requirement).
std::string usage();

/// Parses "x,y,yaw_deg" into a pose with yaw in radians; false on malformed or non-finite input.
bool parse_pose(const std::string& text, ffrs::Pose2D* pose, std::string* error);

/// Parses argv; std::nullopt and `error` set on bad arguments.
std::optional<ClientOptions> parse_args(int argc, const char* const* argv, std::string* error);

/**
 * @brief Runs one exchange: loads the map, publishes it, sends the request, waits for the
 * matching PlanStatus (and, when ok, the Path) and prints the result to `out`.
 * @return an ExitCode
 */
int run_client(const ClientOptions& options, std::ostream& out, std::ostream& err);

}  // namespace ffrs::fastdds_client
