/**
 * @file planner_node.hpp
 * @brief The planner component: subscribes map, goal, robot pose and plan requests over DDS,
 *        plans with the ffrs core and publishes the path and a status for every request.
 *
 * Event-driven: one waitset with a read condition per input and a guard condition for
 * shutdown. A newer request for the same robot pre-empts an older one (pending ones are
 * answered "superseded", the one being planned is cancelled); a map update cancels the plan in
 * flight, which is then planned again on the new map. Every request gets a status; bad input
 * gets a status with the reason, and the component keeps serving. Only paths that passed the
 * core's validation are published. A request that arrives before the first map is held for
 * `map_wait` seconds (discovery of the map publisher may still be under way), then answered
 * no_map; the map's acceptance is itself a status (request id "map", status accepted).
 */
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "ffrs_core/planner.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_dds/planner_config.hpp"

namespace ffrs::dds {

/// @brief Status codes of ffrs_msgs/PlanStatus (see idl/ffrs_msgs/msg/PlanStatus.idl).
enum class StatusCode : std::uint8_t {
  kOk = 0,
  kInvalidInput = 1,
  kStartOutsideMap = 2,
  kGoalOutsideMap = 3,
  kStartInCollision = 4,
  kGoalInCollision = 5,
  kNoPath = 6,
  kTimeout = 7,
  kInvalidPath = 8,
  kSuperseded = 9,
  kNoMap = 10,
  kBadMap = 11,
  kAccepted = 12,
  kWriteFailed = 13,  ///< the path could not be written to DDS (nothing was published)
};
const char* to_string(StatusCode c);
StatusCode status_code(PlanStatus s);

/// @brief The component; construct it, then run() until stop().
class PlannerNode {
 public:
  explicit PlannerNode(const PlannerNodeConfig& cfg);  ///< throws DdsError on set-up failure
  ~PlannerNode();
  /// Serves until stop(); returns 0.
  int run();
  /// Wakes run() and makes it return; safe from a signal handler.
  void stop();
  /// Entity of the guard condition (for signal handlers).
  dds_entity_t guard() const { return guard_; }

 private:
  struct Request {
    std::string id, robot, source;
    bool has_start = false;
    Pose2D start{}, goal{};
    std::string smoother;
    double time_budget = 0.0;
    std::chrono::steady_clock::time_point received;  ///< when the component took it
  };
  void take_maps();
  void take_poses();
  void take_goals();
  void take_requests();
  void serve_pending();
  /// True (and the status published) when a newer pending request for the same robot
  /// supersedes `rq`, which has left the queue.
  bool superseded(const Request& rq);
  /// Without a map: answers the requests held longer than map_wait with no_map (and the
  /// superseded ones), keeps the rest. Returns the wait until the next one expires [ns], or
  /// DDS_INFINITY when none is held.
  dds_duration_t hold_without_map();
  void plan_one(const Request& rq);
  bool cancel_requested(const std::string& robot);
  void publish_status(const std::string& id, const std::string& robot, StatusCode code,
                      const std::string& reason, const PlanResult* r = nullptr);
  Planner* planner_for(const std::string& smoother, std::string* err);

  PlannerNodeConfig cfg_;
  Participant participant_;
  dds_entity_t map_reader_, goal_reader_, pose_reader_, request_reader_;
  dds_entity_t plan_writer_, status_writer_;
  dds_entity_t waitset_, guard_;
  std::shared_ptr<const MapContext> map_;
  std::map<std::string, std::unique_ptr<Planner>> planners_;  // by smoother mode
  std::optional<Pose2D> robot_pose_;
  std::deque<Request> pending_;
  bool map_changed_ = false;
  std::uint64_t counter_ = 0;
};

}  // namespace ffrs::dds
