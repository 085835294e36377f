#include "fake_planner.hpp"

#include <dds/dds.h>

#include <chrono>
#include <cmath>
#include <cstring>

#include "ffrs_msgs/msg/PlanRequest.h"
#include "ffrs_msgs/msg/PlanStatus.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Path.h"

namespace ffrs_test {

namespace {

char* cstr(const std::string& s) { return const_cast<char*>(s.c_str()); }

double yaw_of(const geometry_msgs_msg_dds__Quaternion_& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

ffrs::Pose2D pose_of(const geometry_msgs_msg_dds__Pose_& p) {
  return {p.position.x, p.position.y, yaw_of(p.orientation)};
}

builtin_interfaces_msg_dds__Time_ now_stamp() {
  const dds_time_t t = dds_time();
  builtin_interfaces_msg_dds__Time_ s;
  s.sec = static_cast<int32_t>(t / DDS_NSECS_IN_SEC);
  s.nanosec = static_cast<uint32_t>(t % DDS_NSECS_IN_SEC);
  return s;
}

dds_qos_t* make_qos(bool transient_local, int32_t depth) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q,
                      transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

}  // namespace

FakePlanner::FakePlanner(FakePlannerConfig config) : config_(std::move(config)) {
  participant_ = dds_create_participant(config_.domain, nullptr, nullptr);
  if (participant_ < 0) {
    error_ = std::string("dds_create_participant: ") + dds_strretcode(participant_);
    return;
  }
  const std::string rt = "rt/" + config_.prefix;
  auto topic = [&](const dds_topic_descriptor_t* desc, const std::string& name) {
    return dds_create_topic(participant_, desc, (rt + name).c_str(), nullptr, nullptr);
  };
  auto reader = [&](dds_entity_t t, bool tl, int32_t depth) {
    dds_qos_t* q = make_qos(tl, depth);
    const dds_entity_t r = dds_create_reader(participant_, t, q, nullptr);
    dds_delete_qos(q);
    return r;
  };
  auto writer = [&](dds_entity_t t, bool tl, int32_t depth) {
    dds_qos_t* q = make_qos(tl, depth);
    const dds_entity_t w = dds_create_writer(participant_, t, q, nullptr);
    dds_delete_qos(q);
    return w;
  };
  map_reader_ = reader(topic(&nav_msgs_msg_dds__OccupancyGrid__desc, "map"), true, 1);
  request_reader_ =
      reader(topic(&ffrs_msgs_msg_dds__PlanRequest__desc, "ffrs/plan_request"), false, 1000);
  initialpose_reader_ = reader(
      topic(&geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc, "initialpose"), false, 1);
  goal_reader_ = reader(topic(&geometry_msgs_msg_dds__PoseStamped__desc, "goal_pose"), false, 10);
  status_writer_ =
      writer(topic(&ffrs_msgs_msg_dds__PlanStatus__desc, "ffrs/plan_status"), false, 1000);
  path_writer_ = writer(topic(&nav_msgs_msg_dds__Path__desc, "plan"), true, 1);
  stop_condition_ = dds_create_guardcondition(participant_);
  for (dds_entity_t e : {map_reader_, request_reader_, initialpose_reader_, goal_reader_,
                         status_writer_, path_writer_, stop_condition_}) {
    if (e < 0) {
      error_ = std::string("cannot create the fake planner's entities: ") + dds_strretcode(e);
      return;
    }
  }
  thread_ = std::thread([this] { run(); });
}

FakePlanner::~FakePlanner() {
  if (thread_.joinable()) {
    dds_set_guardcondition(stop_condition_, true);
    thread_.join();
  }
  if (participant_ > 0) dds_delete(participant_);
}

std::optional<ReceivedMap> FakePlanner::map() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return map_;
}

std::vector<ReceivedRequest> FakePlanner::requests() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return requests_;
}

int FakePlanner::initial_poses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return initial_poses_;
}

void FakePlanner::run() {
  const dds_entity_t ws = dds_create_waitset(participant_);
  std::vector<dds_entity_t> conditions;
  for (dds_entity_t r : {map_reader_, request_reader_, initialpose_reader_, goal_reader_}) {
    conditions.push_back(dds_create_readcondition(r, DDS_ANY_STATE));
    dds_waitset_attach(ws, conditions.back(), r);
  }
  dds_waitset_attach(ws, stop_condition_, 0);

  constexpr uint32_t kMax = 16;
  void* samples[kMax];
  dds_sample_info_t infos[kMax];
  for (;;) {
    dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(200));
    bool stop = false;
    dds_read_guardcondition(stop_condition_, &stop);
    if (stop) break;

    std::memset(samples, 0, sizeof(samples));
    dds_return_t n = dds_take(map_reader_, samples, infos, kMax, kMax);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& m = *static_cast<const nav_msgs_msg_dds__OccupancyGrid_*>(samples[i]);
      ReceivedMap r;
      r.width = m.info.width;
      r.height = m.info.height;
      r.resolution = m.info.resolution;
      r.origin_x = m.info.origin.position.x;
      r.origin_y = m.info.origin.position.y;
      r.origin_qw = m.info.origin.orientation.w;
      r.frame_id = m.header.frame_id ? m.header.frame_id : "";
      r.data.assign(m.data._buffer, m.data._buffer + m.data._length);
      std::lock_guard<std::mutex> lock(mutex_);
      map_ = std::move(r);
    }
    if (n > 0) dds_return_loan(map_reader_, samples, n);

    std::memset(samples, 0, sizeof(samples));
    n = dds_take(initialpose_reader_, samples, infos, kMax, kMax);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& m =
          *static_cast<const geometry_msgs_msg_dds__PoseWithCovarianceStamped_*>(samples[i]);
      std::lock_guard<std::mutex> lock(mutex_);
      initial_pose_ = pose_of(m.pose.pose);
      ++initial_poses_;
    }
    if (n > 0) dds_return_loan(initialpose_reader_, samples, n);

    std::vector<ReceivedRequest> todo;
    std::memset(samples, 0, sizeof(samples));
    n = dds_take(request_reader_, samples, infos, kMax, kMax);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& m = *static_cast<const ffrs_msgs_msg_dds__PlanRequest_*>(samples[i]);
      ReceivedRequest r;
      r.source = "plan_request";
      r.request_id = m.request_id ? m.request_id : "";
      r.has_start = m.has_start;
      r.start = pose_of(m.start.pose);
      r.goal = pose_of(m.goal.pose);
      r.start_frame = m.start.header.frame_id ? m.start.header.frame_id : "";
      r.goal_frame = m.goal.header.frame_id ? m.goal.header.frame_id : "";
      r.goal_qz = m.goal.pose.orientation.z;
      r.goal_qw = m.goal.pose.orientation.w;
      todo.push_back(r);
    }
    if (n > 0) dds_return_loan(request_reader_, samples, n);

    std::memset(samples, 0, sizeof(samples));
    n = dds_take(goal_reader_, samples, infos, kMax, kMax);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& m = *static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(samples[i]);
      ReceivedRequest r;
      r.source = "goal_pose";
      char id[64];
      std::snprintf(id, sizeof(id), "goal_pose/%d.%09u", static_cast<int>(m.header.stamp.sec),
                    static_cast<unsigned>(m.header.stamp.nanosec));
      r.request_id = id;
      r.goal = pose_of(m.pose);
      r.goal_frame = m.header.frame_id ? m.header.frame_id : "";
      r.goal_qz = m.pose.orientation.z;
      r.goal_qw = m.pose.orientation.w;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (initial_pose_) {
          r.has_start = true;
          r.start = *initial_pose_;
        }
      }
      todo.push_back(r);
    }
    if (n > 0) dds_return_loan(goal_reader_, samples, n);

    for (const auto& r : todo) answer(r);
  }
  for (dds_entity_t c : conditions) dds_delete(c);
  dds_delete(ws);
}

void FakePlanner::answer(const ReceivedRequest& r) {
  bool have_map = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    requests_.push_back(r);
    have_map = map_.has_value();
  }
  if (!have_map) {
    publish_status(r.request_id, 10, "no_map", "no map received", 0.0, 0);
  } else if (!r.has_start) {
    publish_status(r.request_id, 1, "invalid_input", "no start pose", 0.0, 0);
  } else if (r.goal.x < 0.0) {
    publish_status(r.request_id, 5, "goal_in_collision", "goal cell is blocked", 0.0, 0);
  } else {
    const double length = std::hypot(r.goal.x - r.start.x, r.goal.y - r.start.y);
    publish_status(r.request_id, 12, "accepted", "", 0.0, 0);
    if (config_.status_before_path) {
      publish_status(r.request_id, 0, "ok", "", length, 2);
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      publish_path(r.start, r.goal);
    } else {
      publish_path(r.start, r.goal);
      publish_status(r.request_id, 0, "ok", "", length, 2);
    }
  }
}

void FakePlanner::publish_status(const std::string& request_id, std::uint8_t status,
                                 const char* name, const char* reason, double length,
                                 std::uint32_t points) {
  const std::string frame = "map";
  const std::string robot = "fake";
  const std::string id = request_id;
  const std::string status_name = name;
  const std::string why = reason;
  ffrs_msgs_msg_dds__PlanStatus_ s;
  std::memset(&s, 0, sizeof(s));
  s.header.stamp = now_stamp();
  s.header.frame_id = cstr(frame);
  s.request_id = cstr(id);
  s.robot_id = cstr(robot);
  s.status = status;
  s.status_name = cstr(status_name);
  s.reason = cstr(why);
  s.search_ms = 1.25;
  s.smooth_ms = 0.5;
  s.total_ms = 1.75;
  s.length = length;
  s.max_curvature = 0.0;
  s.goal_heading_error = 0.0;
  s.points = points;
  dds_write(status_writer_, &s);
}

void FakePlanner::publish_path(const ffrs::Pose2D& start, const ffrs::Pose2D& goal) {
  const std::string frame = "map";
  geometry_msgs_msg_dds__PoseStamped_ poses[2];
  std::memset(poses, 0, sizeof(poses));
  const ffrs::Pose2D ends[2] = {start, goal};
  const auto stamp = now_stamp();
  for (int k = 0; k < 2; ++k) {
    poses[k].header.stamp = stamp;
    poses[k].header.frame_id = cstr(frame);
    poses[k].pose.position.x = ends[k].x;
    poses[k].pose.position.y = ends[k].y;
    poses[k].pose.orientation.z = std::sin(0.5 * ends[k].yaw);
    poses[k].pose.orientation.w = std::cos(0.5 * ends[k].yaw);
  }
  nav_msgs_msg_dds__Path_ path;
  std::memset(&path, 0, sizeof(path));
  path.header.stamp = stamp;
  path.header.frame_id = cstr(frame);
  path.poses._buffer = poses;
  path.poses._length = 2;
  path.poses._maximum = 2;
  path.poses._release = false;
  dds_write(path_writer_, &path);
}

}  // namespace ffrs_test
