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
 * restarted coordinator publishes nothing that conflicts with them; a plan set that was
 * superseded is not republished. A mission whose id was already planned is never planned
 * again: the current one is answered with the published plan, an older one "superseded".
 *
 * Hazard zones: headquarters' set on topics.hazard_zones (ffrs_msgs/HazardZones, transient
 * local) replaces the previous one; on a valid set every pair's planner is rebuilt with it, so
 * that the next mission keeps every route and the laid hose out of the zones, and the active
 * missions are re-checked (replanning below; the log says which published plan enters a new
 * zone). A set that is refused (frame, geometry, limits) is logged with the reason and the
 * previous set is kept.
 *
 * Fire missions: every status carries the fire; the final one the zone radii, the chosen
 * shooting pose, the time until water flows and the candidates with their verdicts; the reason
 * of a planned fire mission says why the pose was chosen (FireReport::summary).
 *
 * Memory: every mission id's last state is kept (the newest `mission_retention` ids) in
 * `<state_file>.missions`, written before each status. A mission that was accepted or being
 * planned when the process died is answered after the restart: rejected, "lost: ...", so that
 * every mission ends with a final status; it may be sent again.
 *
 * Fleet: the configuration lists the robot pairs (CoordinatorConfig::pairs, each robot's pose
 * and plan topics named by its id). A mission may name a pair (Mission.pair_id); one that
 * names a busy pair supersedes that pair's mission. Missions without a pair that arrive
 * together are assigned jointly to the free pairs (coordinator::FleetPlanner::assign: least
 * total, or worst, time until water flows); a mission that gets no pair is rejected with the
 * reason. With a single pair a new mission supersedes the current one, as it always did. Laid
 * hoses (and parked shooters) of the other pairs are obstacles of every plan.
 *
 * Replanning: a map update, a changed zone set, a new mission (its hose) or a robot farther
 * than fleet.deviation_limit from its route makes the coordinator re-check every active
 * mission from its robots' progress and replan only the invalidated ones; a new revision is
 * published (routes, schedule with the revision, status with the revision and its reason), an
 * unchanged one is not. A mission that cannot be replanned is rejected ("no replan: ...").
 * Progress statuses (distance along and deviation of both robots) follow the robots' poses, at
 * most one per fleet.progress_period per mission. The state file (version 3) keeps every pair's
 * plan, revision and request, so that a restarted coordinator publishes the same plans and
 * replans them when the world has changed.
 */
#pragma once

#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ffrs_coordinator/fleet.hpp"
#include "ffrs_coordinator/mission_planner.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_fleet/coordinator_config.hpp"
#include "ffrs_fleet/mission_intake.hpp"
#include "ffrs_fleet/state_store.hpp"
#include "ffrs_msgs/msg/HazardZones.h"

namespace ffrs::fleet {

/// @brief The component; construct, then run() until stop().
class CoordinatorNode {
 public:
  explicit CoordinatorNode(const CoordinatorConfig& cfg);  ///< throws dds::DdsError
  ~CoordinatorNode();
  int run();
  dds_entity_t guard() const { return guard_; }

 private:
  /// DDS entities and published state of one pair.
  struct PairIo {
    dds_entity_t shooter_pose_r = 0, hose_pose_r = 0;
    dds_entity_t schedule_w = 0, shooter_plan_w = 0, hose_plan_w = 0, rollback_w = 0, laid_w = 0;
    std::optional<PublishedPlan> published;  ///< the plan set on the writers now
    std::string current_mission;             ///< "": the pair is free
    std::chrono::steady_clock::time_point last_progress{};
    double shown_s_shooter = 0, shown_s_hose = 0, shown_dev = 0;  ///< of the last progress status
  };

  void take_inputs();
  /// Applies a received hazard-zone set, or refuses it with the reason; true when applied.
  bool take_zones(const ffrs_msgs_msg_dds__HazardZones_& msg);
  /// Answers a batch of received missions: rejected, already planned, or assigned and planned.
  void handle_missions(std::vector<MissionIntake> missions);
  /// Publishes a planned (or restored) plan set of a pair and makes it active.
  void publish_for_pair(std::size_t pair, const coordinator::MissionPlan& plan,
                        const coordinator::ActiveMission& active);
  /// Supersedes the pair's current mission (state first) with `reason`.
  void supersede(std::size_t pair, const std::string& reason);
  /// Publishes the outcome of a re-check (new revisions, failures).
  void apply_replans(const std::vector<coordinator::FleetPlanner::Replan>& replans);
  void publish_progress();
  /// `remember` false (progress reports): the mission ledger (state file) is not rewritten.
  void publish_status(const std::string& id, coordinator::MissionState state,
                      const std::string& reason, const PublishedPlan* plan = nullptr, int pair = -1,
                      bool remember = true);
  /// Writes the plan set; "" when every write succeeded, else the first failed one and why.
  std::string publish_plan(const PairIo& io, const PublishedPlan& plan);
  void save_state();
  void restore_state();
  void remember(const std::string& id, coordinator::MissionState state, const std::string& reason);
  std::string ledger_file() const { return cfg_.state_file + ".missions"; }
  bool newer_mission_waiting();
  /// Map and every robot's pose in (several pairs: or map_wait since the start and the map).
  bool ready() const;
  /// What a held mission still waits for ("" when ready).
  std::string waiting_for() const;
  /// Wait until the held mission expires [ns]; DDS_INFINITY when none is held.
  dds_duration_t held_wait() const;
  /// Index of the pair whose current mission is `id`, -1 when none.
  int pair_of_mission(const std::string& id) const;

  CoordinatorConfig cfg_;
  dds::Participant participant_;
  dds_entity_t mission_r_, map_r_, zones_r_;
  dds_entity_t status_w_;
  dds_entity_t waitset_, guard_;
  std::vector<PairIo> io_;
  coordinator::FleetPlanner fleet_;
  const std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  /// Valid missions that arrived before the map or the poses.
  struct HeldMission {
    MissionIntake mission;
    std::chrono::steady_clock::time_point received;
  };
  std::vector<HeldMission> held_;
  std::map<std::string, MissionRecord> ledger_;
  std::deque<std::string> ledger_order_;  ///< ids, oldest first
};

}  // namespace ffrs::fleet
