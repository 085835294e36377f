/**
 * @file coordinator_node.hpp
 * @brief The fleet coordinator component: subscribes missions, the map and both robots' poses
 *        over DDS, plans the mission in-process with ffrs_coordinator (the core library, no DDS),
 *        and publishes each robot's route, the rollback, the laid hose, the schedule and the
 *        mission status, all TRANSIENT_LOCAL so that a robot that (re)starts late gets its
 *        current plan.
 *
 * In-process rather than through the planner component: a mission needs several dependent
 * core plans (the hose robot's junction depends on the shooter's route, the rollback on both
 * robots' final poses and a map with the shooter blocked) and checks between them; over DDS
 * each would cost a round trip and the coordinator would need the map anyway.
 *
 * Restarts: with `state_file` set, every published plan set (routes, laid hose, schedule, the
 * mission id and its figures) is also written to that file (atomically: a temporary file,
 * fsync, rename). At start-up the file is read and the same samples, with their original time
 * stamps, are published again, so robots that start late still get the current plans and the
 * restarted coordinator publishes nothing that conflicts with them. A mission whose id was
 * already planned is answered with the published plan, never planned again.
 */
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ffrs_coordinator/mission_planner.hpp"
#include "ffrs_dds/convert.hpp"
#include "ffrs_dds/dds.hpp"

namespace ffrs::fleet {

/// @brief Configuration of the coordinator (YAML: config/coordinator.yaml).
struct CoordinatorConfig {
  int domain_id = 0;
  std::string topic_prefix;
  dds::SecurityConfig security;  ///< dds.security {keystore, identity}; empty: unsecured
  /// [s] dds.map_wait: a mission that arrives before the map or a robot's pose is held this
  /// long (discovery may still be under way), then rejected with the reason.
  double map_wait = 5.0;
  std::string frame_id = "map";
  struct Topics {
    std::string mission = "ffrs/mission";
    std::string mission_status = "ffrs/mission_status";
    std::string schedule = "ffrs/schedule";
    std::string map = "map";
    std::string shooter_pose = "shooter/pose";  ///< geometry_msgs/PoseStamped
    std::string hose_pose = "hose/pose";        ///< geometry_msgs/PoseStamped
    std::string shooter_plan = "shooter/plan";
    std::string hose_plan = "hose/plan";
    std::string rollback_plan = "hose/rollback_plan";
    std::string laid_hose = "hose/laid_hose";
  } topics;
  dds::MapLimits map_limits;
  coordinator::MissionPlannerConfig mission;
  /// File holding the last published plan set, republished at start-up ("": none). Key
  /// `state_file`.
  std::string state_file;
};

/// @brief What the coordinator last published for a mission: exactly the samples written, so
/// that a restarted coordinator can publish them again unchanged.
struct PublishedPlan {
  std::string mission_id;
  bool current = true;                      ///< false once superseded by a newer mission
  std::int32_t sec = 0;                     ///< header stamp of every published sample [s]
  std::uint32_t nanosec = 0;                ///< [ns]
  Path shooter, hose, rollback, laid_hose;  ///< poses [m, rad]
  double hose_start_delay = 0.0;            ///< [s]
  std::vector<coordinator::ScheduleSample> schedule;
  double plan_ms = 0, shooter_length = 0, hose_route_length = 0, rollback_length = 0,
         hose_used = 0;  ///< figures of the MissionStatus [ms, m]
};

/// @brief Writes `plan` to `path` atomically (temporary file, fsync, rename); false with a
/// reason on failure. Doubles are written in hexadecimal, so they read back bit for bit.
bool save_published_plan(const std::string& path, const PublishedPlan& plan, std::string* error);
/// @brief Reads a file written by save_published_plan; std::nullopt with a reason when it is
/// missing or malformed.
std::optional<PublishedPlan> load_published_plan(const std::string& path, std::string* error);

/// @brief Parses YAML text into `cfg`; errors name the key.
bool parse_coordinator_config(const std::string& yaml_text, CoordinatorConfig* cfg,
                              std::string* error);
bool load_coordinator_config(const std::string& path, CoordinatorConfig* cfg, std::string* error);

/// @brief The component; construct, then run() until stop().
class CoordinatorNode {
 public:
  explicit CoordinatorNode(const CoordinatorConfig& cfg);  ///< throws dds::DdsError
  ~CoordinatorNode();
  int run();
  dds_entity_t guard() const { return guard_; }

 private:
  void take_inputs();
  void handle_mission(const void* mission_msg);
  void publish_status(const std::string& id, coordinator::MissionState state,
                      const std::string& reason, const PublishedPlan* plan = nullptr);
  /// Writes the plan set; "" when every write succeeded, else the first failed one and why.
  std::string publish_plan(const PublishedPlan& plan);
  void save_state();
  void restore_state();
  bool newer_mission_waiting();
  bool ready() const { return map_ && planner_ && shooter_pose_ && hose_pose_; }
  /// Wait until the held mission expires [ns]; DDS_INFINITY when none is held.
  dds_duration_t held_wait() const;

  CoordinatorConfig cfg_;
  dds::Participant participant_;
  dds_entity_t mission_r_, map_r_, shooter_pose_r_, hose_pose_r_;
  dds_entity_t status_w_, schedule_w_, shooter_plan_w_, hose_plan_w_, rollback_w_, laid_w_;
  dds_entity_t waitset_, guard_;
  std::shared_ptr<const MapContext> map_;
  std::unique_ptr<coordinator::MissionPlanner> planner_;
  std::optional<Pose2D> shooter_pose_, hose_pose_;
  std::string current_mission_;
  std::optional<PublishedPlan> published_;  ///< the plan set on the writers now
  /// A mission that arrived before the map or the poses (its strings, but for the id, cleared).
  struct HeldMission {
    std::string id;
    std::shared_ptr<void> msg;  ///< ffrs_msgs_msg_dds__Mission_
    std::chrono::steady_clock::time_point received;
  };
  std::optional<HeldMission> held_;
};

}  // namespace ffrs::fleet
