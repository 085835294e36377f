/**
 * @file topics.hpp
 * @brief The ffrs topic table: every topic's default name, message type and QoS profile, in
 *        one place for the planner, the coordinator, the tools, the Fast DDS client and the
 *        tests. Free of any DDS implementation.
 *
 * Names are ROS 2 names without the "rt/" prefix that ROS 2 puts on the DDS topic; the DDS
 * topic is "rt/" + prefix + name (ros_topic()). Types are the ROS 2 message names and the DDS
 * type names that the IDL in idl/ generates (the names ROS 2 uses on the wire). The profiles
 * are the QoS that ROS 2 nodes use for the same kinds of data: a map server's transient-local
 * map, rviz2's goal, a latched plan.
 */
#pragma once

#include <string>

namespace ffrs::topics {

/// @brief QoS profiles of the ffrs topics.
enum class Profile {
  kMap,            ///< RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1: late joiners receive the map
  kPlan,           ///< RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1: a robot (re)starting gets its plan
  kCommand,        ///< RELIABLE, VOLATILE, KEEP_LAST 1000: requests (none lost in bursts)
  kStatus,         ///< RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1000: a reader that matched just now
                   ///< still gets the answer written a moment ago
  kGoal,           ///< RELIABLE, VOLATILE, KEEP_LAST 10: what rviz2 publishes goals with
  kPose,           ///< RELIABLE, VOLATILE, KEEP_LAST 1: robot poses, latest wins
  kMissionStatus,  ///< RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 16: the last missions' outcomes
};

/// @brief A QoS choice: reliability, durability, history depth.
struct QosSpec {
  bool reliable = true;
  bool transient_local = false;
  int depth = 1;  ///< KEEP_LAST depth (>= 1)
};

/// @brief The QoS of a profile.
constexpr QosSpec qos(Profile p) {
  switch (p) {
    case Profile::kMap:
    case Profile::kPlan:
      return {true, true, 1};
    case Profile::kCommand:
      return {true, false, 1000};
    case Profile::kStatus:
      return {true, true, 1000};
    case Profile::kGoal:
      return {true, false, 10};
    case Profile::kPose:
      return {true, false, 1};
    case Profile::kMissionStatus:
      return {true, true, 16};
  }
  return {};
}

/// @brief KEEP_LAST depth of the readers of latched (KEEP_LAST 1, transient local) topics such
/// as the map: when several writers publish (two map servers), their samples may arrive
/// together, and a reader of depth 1 would keep only the last to arrive, not the one that the
/// reader's rule (the newest header stamp) would choose.
inline constexpr int kLatchedReaderDepth = 8;

/// @brief The QoS of a reader of `spec`'s topic: latched topics read with kLatchedReaderDepth.
constexpr QosSpec reader_qos(QosSpec spec) {
  if (spec.transient_local && spec.depth < kLatchedReaderDepth) spec.depth = kLatchedReaderDepth;
  return spec;
}

/// @brief One topic: default name (without "rt/"), ROS 2 type, DDS type and QoS profile.
struct Topic {
  const char* name;
  const char* ros_type;
  const char* dds_type;
  Profile profile;
};

// Planner.
inline constexpr Topic kMap{"map", "nav_msgs/msg/OccupancyGrid",
                            "nav_msgs::msg::dds_::OccupancyGrid_", Profile::kMap};
inline constexpr Topic kGoalPose{"goal_pose", "geometry_msgs/msg/PoseStamped",
                                 "geometry_msgs::msg::dds_::PoseStamped_", Profile::kGoal};
/// The robot's pose for goal_pose requests (PoseWithCovarianceStamped by default, as rviz2's
/// "2D Pose Estimate"; the planner can be configured to read PoseStamped instead).
inline constexpr Topic kInitialPose{"initialpose", "geometry_msgs/msg/PoseWithCovarianceStamped",
                                    "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_",
                                    Profile::kPose};
inline constexpr Topic kPlanRequest{"ffrs/plan_request", "ffrs_msgs/msg/PlanRequest",
                                    "ffrs_msgs::msg::dds_::PlanRequest_", Profile::kCommand};
inline constexpr Topic kPlan{"plan", "nav_msgs/msg/Path", "nav_msgs::msg::dds_::Path_",
                             Profile::kPlan};
/// Headquarters' hazard zones (planner and coordinator); latched like the map.
inline constexpr Topic kHazardZones{"ffrs/hazard_zones", "ffrs_msgs/msg/HazardZones",
                                    "ffrs_msgs::msg::dds_::HazardZones_", Profile::kMap};
inline constexpr Topic kPlanStatus{"ffrs/plan_status", "ffrs_msgs/msg/PlanStatus",
                                   "ffrs_msgs::msg::dds_::PlanStatus_", Profile::kStatus};
// Coordinator.
inline constexpr Topic kMission{"ffrs/mission", "ffrs_msgs/msg/Mission",
                                "ffrs_msgs::msg::dds_::Mission_", Profile::kCommand};
inline constexpr Topic kMissionStatus{"ffrs/mission_status", "ffrs_msgs/msg/MissionStatus",
                                      "ffrs_msgs::msg::dds_::MissionStatus_",
                                      Profile::kMissionStatus};
inline constexpr Topic kSchedule{"ffrs/schedule", "ffrs_msgs/msg/Schedule",
                                 "ffrs_msgs::msg::dds_::Schedule_", Profile::kPlan};
inline constexpr Topic kShooterPose{"shooter/pose", "geometry_msgs/msg/PoseStamped",
                                    "geometry_msgs::msg::dds_::PoseStamped_", Profile::kPose};
inline constexpr Topic kHosePose{"hose/pose", "geometry_msgs/msg/PoseStamped",
                                 "geometry_msgs::msg::dds_::PoseStamped_", Profile::kPose};
inline constexpr Topic kShooterPlan{"shooter/plan", "nav_msgs/msg/Path",
                                    "nav_msgs::msg::dds_::Path_", Profile::kPlan};
inline constexpr Topic kHosePlan{"hose/plan", "nav_msgs/msg/Path", "nav_msgs::msg::dds_::Path_",
                                 Profile::kPlan};
inline constexpr Topic kRollbackPlan{"hose/rollback_plan", "nav_msgs/msg/Path",
                                     "nav_msgs::msg::dds_::Path_", Profile::kPlan};
inline constexpr Topic kLaidHose{"hose/laid_hose", "nav_msgs/msg/Path",
                                 "nav_msgs::msg::dds_::Path_", Profile::kPlan};

// Foxglove bridge (ffrs_bridge): what the routes, hose, fire and zones look like, and the
// static map frame that a 3D view needs.
inline constexpr Topic kMarkers{"markers", "visualization_msgs/msg/MarkerArray",
                                "visualization_msgs::msg::dds_::MarkerArray_", Profile::kPlan};
inline constexpr Topic kTfStatic{"tf_static", "tf2_msgs/msg/TFMessage",
                                 "tf2_msgs::msg::dds_::TFMessage_", Profile::kMap};

/// Every topic of the table, in the order of the README's topic table.
inline constexpr Topic kAll[] = {
    kMap,         kGoalPose, kInitialPose,   kPlanRequest, kPlan,        kPlanStatus,
    kHazardZones, kMission,  kMissionStatus, kSchedule,    kShooterPose, kHosePose,
    kShooterPlan, kHosePlan, kRollbackPlan,  kLaidHose,    kMarkers,     kTfStatic};

/// @brief The DDS topic of a ROS 2 topic name: "rt/" + prefix + name.
inline std::string ros_topic(const std::string& prefix, const std::string& name) {
  return "rt/" + prefix + name;
}

}  // namespace ffrs::topics
