/**
 * @file coordinator_config.hpp
 * @brief Configuration of the fleet coordinator and its strict YAML reader
 *        (config/coordinator.yaml; every key in config/README.md).
 */
#pragma once

#include <string>
#include <vector>

#include "ffrs_coordinator/fleet.hpp"
#include "ffrs_coordinator/mission.hpp"
#include "ffrs_dds/convert.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_interfaces/topics.hpp"

namespace ffrs::fleet {

/// @brief One robot pair and its topics (names without "rt/").
struct PairConfig {
  coordinator::PairSpec spec;  ///< ids and vehicle models
  struct Topics {
    std::string shooter_pose, hose_pose;  ///< geometry_msgs/PoseStamped (in)
    std::string shooter_plan, hose_plan, rollback_plan, laid_hose;  ///< nav_msgs/Path (out)
    std::string schedule;                                           ///< ffrs_msgs/Schedule (out)
  } topics;
};

/// @brief Configuration of the coordinator (YAML: config/coordinator.yaml).
struct CoordinatorConfig {
  int domain_id = 0;
  std::string topic_prefix;
  dds::SecurityConfig security;  ///< dds.security {keystore, identity}; empty: unsecured
  /// [s] dds.map_wait: a mission that arrives before the map or a robot's pose is held this
  /// long (discovery may still be under way), then rejected with the reason.
  double map_wait = 5.0;
  std::string frame_id = "map";
  /// Topic names without "rt/"; the defaults and every QoS come from the topic table.
  struct Topics {
    std::string mission = topics::kMission.name;
    std::string mission_status = topics::kMissionStatus.name;
    std::string schedule = topics::kSchedule.name;
    std::string map = topics::kMap.name;
    std::string shooter_pose = topics::kShooterPose.name;  ///< geometry_msgs/PoseStamped
    std::string hose_pose = topics::kHosePose.name;        ///< geometry_msgs/PoseStamped
    std::string shooter_plan = topics::kShooterPlan.name;
    std::string hose_plan = topics::kHosePlan.name;
    std::string rollback_plan = topics::kRollbackPlan.name;
    std::string laid_hose = topics::kLaidHose.name;
    std::string hazard_zones = topics::kHazardZones.name;  ///< ffrs_msgs/HazardZones (in)
  } topics;
  dds::MapLimits map_limits;
  coordinator::MissionPlannerConfig mission;
  /// File holding the last published plan set, republished at start-up ("": none). Key
  /// `state_file`; the mission ledger is kept beside it in `<state_file>.missions`.
  std::string state_file;
  /// Mission ids remembered (their last state, whether planned), oldest forgotten first. Key
  /// `mission_retention`.
  int mission_retention = 1000;
  /// The robot pairs. Key `pairs`: a list of {id, shooter: {id, robot keys}, hose: {id, robot
  /// keys}}, topics `<shooter id>/pose`, `<shooter id>/plan`, `<hose id>/pose`, `<hose id>/plan`,
  /// `<hose id>/rollback_plan`, `<hose id>/laid_hose`, `<pair id>/schedule`. Without the key:
  /// one pair "pair1" of the robots `shooter:` and `hose:` on the topics of `topics:`.
  std::vector<PairConfig> pairs;
  bool pairs_listed = false;       ///< `pairs` was given (a later parse keeps the list)
  coordinator::FleetParams fleet;  ///< key `fleet`: obstacles between pairs, deviation limit
  /// [s] key `fleet.progress_period`: least time between two progress statuses of a mission.
  double progress_period = 1.0;
  /// Key `fleet.pose_type`: the robots' pose topics carry geometry_msgs/PoseStamped (false) or
  /// PoseWithCovarianceStamped (true, as a localisation such as AMCL publishes).
  bool pose_with_covariance = false;
};

/**
 * @brief Parses YAML text into `cfg` (keys left out keep the values in `cfg`); errors name the
 * key. A robot section (`shooter:`, `hose:`) either gives the inline keys (length, width,
 * rear_overhang [m], kappa_max [1/m]) or `profile: FILE`, a vehicle profile
 * (config/profiles/NAME.yaml) whose `robot:` section is used.
 * @param base_dir  directory that relative profile paths are resolved against ("": the cwd)
 */
bool parse_coordinator_config(const std::string& yaml_text, CoordinatorConfig* cfg,
                              std::string* error, const std::string& base_dir = "");

/// @brief Reads a configuration file; profile paths are relative to the file's directory.
bool load_coordinator_config(const std::string& path, CoordinatorConfig* cfg, std::string* error);

}  // namespace ffrs::fleet
