// A tiny stand-in for the ffrs planner, written with the Cyclone DDS C API: it subscribes to the
// map, PlanRequests, initialpose and goal_pose (ROS 2 names, QoS as the real planner) and answers
// every request with a PlanStatus and a straight 2-pose Path from start to goal.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ffrs_core/types.hpp"

namespace ffrs_test {

struct FakePlannerConfig {
  int domain = 0;
  std::string prefix;               ///< inserted after "rt/" in every topic name
  bool status_before_path = false;  ///< publish the status first and the path 300 ms later
};

struct ReceivedMap {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  float resolution = 0.0f;
  double origin_x = 0.0;
  double origin_y = 0.0;
  double origin_qw = 0.0;
  std::string frame_id;
  std::vector<std::int8_t> data;
};

struct ReceivedRequest {
  std::string source;  ///< "plan_request" or "goal_pose"
  std::string request_id;
  bool has_start = false;
  ffrs::Pose2D start;
  ffrs::Pose2D goal;
  std::string start_frame;
  std::string goal_frame;
  double goal_qz = 0.0;
  double goal_qw = 0.0;
};

/// Answers: status 10 no_map before a map arrived, 5 goal_in_collision for goal x < 0,
/// 1 invalid_input for a goal_pose without an initial pose, otherwise 12 accepted followed by
/// the Path and 0 ok.
class FakePlanner {
 public:
  explicit FakePlanner(FakePlannerConfig config);
  ~FakePlanner();
  FakePlanner(const FakePlanner&) = delete;
  FakePlanner& operator=(const FakePlanner&) = delete;

  bool started() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  std::optional<ReceivedMap> map() const;
  std::vector<ReceivedRequest> requests() const;
  int initial_poses() const;

 private:
  void run();
  void answer(const ReceivedRequest& request);
  void publish_status(const std::string& request_id, std::uint8_t status, const char* name,
                      const char* reason, double length, std::uint32_t points);
  void publish_path(const ffrs::Pose2D& start, const ffrs::Pose2D& goal);

  FakePlannerConfig config_;
  std::string error_;
  std::int32_t participant_ = 0;
  std::int32_t map_reader_ = 0;
  std::int32_t request_reader_ = 0;
  std::int32_t initialpose_reader_ = 0;
  std::int32_t goal_reader_ = 0;
  std::int32_t status_writer_ = 0;
  std::int32_t path_writer_ = 0;
  std::int32_t stop_condition_ = 0;
  std::thread thread_;

  mutable std::mutex mutex_;
  std::optional<ReceivedMap> map_;
  std::optional<ffrs::Pose2D> initial_pose_;
  int initial_poses_ = 0;
  std::vector<ReceivedRequest> requests_;
};

}  // namespace ffrs_test
