#include "ffrs_dds/planner_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "ffrs_dds/convert.hpp"
#include "ffrs_msgs/msg/PlanRequest.h"
#include "ffrs_msgs/msg/PlanStatus.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Path.h"

namespace ffrs::dds {

const char* to_string(StatusCode c) {
  switch (c) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kInvalidInput:
      return "invalid_input";
    case StatusCode::kStartOutsideMap:
      return "start_outside_map";
    case StatusCode::kGoalOutsideMap:
      return "goal_outside_map";
    case StatusCode::kStartInCollision:
      return "start_in_collision";
    case StatusCode::kGoalInCollision:
      return "goal_in_collision";
    case StatusCode::kNoPath:
      return "no_path";
    case StatusCode::kTimeout:
      return "timeout";
    case StatusCode::kInvalidPath:
      return "invalid_path";
    case StatusCode::kSuperseded:
      return "superseded";
    case StatusCode::kNoMap:
      return "no_map";
    case StatusCode::kBadMap:
      return "bad_map";
    case StatusCode::kAccepted:
      return "accepted";
    case StatusCode::kWriteFailed:
      return "write_failed";
  }
  return "?";
}

StatusCode status_code(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk:
      return StatusCode::kOk;
    case PlanStatus::kInvalidInput:
      return StatusCode::kInvalidInput;
    case PlanStatus::kStartOutsideMap:
      return StatusCode::kStartOutsideMap;
    case PlanStatus::kGoalOutsideMap:
      return StatusCode::kGoalOutsideMap;
    case PlanStatus::kStartInCollision:
      return StatusCode::kStartInCollision;
    case PlanStatus::kGoalInCollision:
      return StatusCode::kGoalInCollision;
    case PlanStatus::kNoPath:
      return StatusCode::kNoPath;
    case PlanStatus::kTimeout:
      return StatusCode::kTimeout;
    case PlanStatus::kInvalidPath:
      return StatusCode::kInvalidPath;
    case PlanStatus::kCancelled:
      return StatusCode::kSuperseded;
  }
  return StatusCode::kInvalidInput;
}

namespace {

std::string str(const char* s) { return s ? std::string(s) : std::string(); }

}  // namespace

PlannerNode::PlannerNode(const PlannerNodeConfig& cfg)
    : cfg_(cfg), participant_(static_cast<dds_domainid_t>(cfg.domain_id), cfg.security) {
  const std::string& pre = cfg_.topic_prefix;
  map_reader_ = participant_.reader(&nav_msgs_msg_dds__OccupancyGrid__desc,
                                    ros_topic(pre, cfg_.topics.map), cfg_.qos.map);
  goal_reader_ = participant_.reader(&geometry_msgs_msg_dds__PoseStamped__desc,
                                     ros_topic(pre, cfg_.topics.goal), cfg_.qos.goal);
  pose_reader_ = participant_.reader(cfg_.robot_pose_type == PoseType::kPoseStamped
                                         ? &geometry_msgs_msg_dds__PoseStamped__desc
                                         : &geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc,
                                     ros_topic(pre, cfg_.topics.robot_pose), cfg_.qos.robot_pose);
  request_reader_ =
      participant_.reader(&ffrs_msgs_msg_dds__PlanRequest__desc,
                          ros_topic(pre, cfg_.topics.plan_request), cfg_.qos.plan_request);
  plan_writer_ = participant_.writer(&nav_msgs_msg_dds__Path__desc,
                                     ros_topic(pre, cfg_.topics.plan), cfg_.qos.plan);
  status_writer_ =
      participant_.writer(&ffrs_msgs_msg_dds__PlanStatus__desc,
                          ros_topic(pre, cfg_.topics.plan_status), cfg_.qos.plan_status);
  waitset_ = check(dds_create_waitset(participant_.get()), "dds_create_waitset");
  guard_ = check(dds_create_guardcondition(participant_.get()), "dds_create_guardcondition");
  check(dds_waitset_attach(waitset_, guard_, 0), "attach guard");
  const dds_entity_t readers[] = {map_reader_, goal_reader_, pose_reader_, request_reader_};
  for (dds_entity_t r : readers) {
    const dds_entity_t rc =
        check(dds_create_readcondition(r, DDS_ANY_STATE), "dds_create_readcondition");
    check(dds_waitset_attach(waitset_, rc, r), "attach read condition");
  }
}

PlannerNode::~PlannerNode() = default;

void PlannerNode::stop() { dds_set_guardcondition(guard_, true); }

int PlannerNode::run() {
  std::fprintf(stderr, "ffrs_planner: serving robot '%s' on domain %d, topics rt/%s{%s,%s,%s,%s}\n",
               cfg_.robot_id.c_str(), cfg_.domain_id, cfg_.topic_prefix.c_str(),
               cfg_.topics.map.c_str(), cfg_.topics.goal.c_str(), cfg_.topics.plan_request.c_str(),
               cfg_.topics.plan.c_str());
  dds_duration_t wait = DDS_INFINITY;
  while (true) {
    dds_attach_t triggered[8];
    const dds_return_t n = dds_waitset_wait(waitset_, triggered, 8, wait);
    if (n < 0) {
      std::fprintf(stderr, "ffrs_planner: waitset: %s\n", dds_strretcode(n));
      return 1;
    }
    bool stopping = false;
    dds_read_guardcondition(guard_, &stopping);
    if (stopping) break;
    take_maps();
    take_poses();
    take_goals();
    take_requests();
    wait = map_ ? (serve_pending(), DDS_INFINITY) : hold_without_map();
  }
  std::fprintf(stderr, "ffrs_planner: shutting down\n");
  return 0;
}

void PlannerNode::take_maps() {
  take_each<nav_msgs_msg_dds__OccupancyGrid_>(map_reader_, [&](const auto& m) {
    std::string err;
    if (!frame_matches(m.header.frame_id, cfg_.frame_id)) {
      publish_status(
          "map", cfg_.robot_id, StatusCode::kBadMap,
          "map frame '" + clip_text(m.header.frame_id) + "' is not '" + cfg_.frame_id + "'");
      return;
    }
    auto grid = grid_from_msg(m, cfg_.map_limits, &err);
    if (!grid) {
      publish_status("map", cfg_.robot_id, StatusCode::kBadMap, "map rejected: " + err);
      return;
    }
    map_ = std::make_shared<const MapContext>(std::move(*grid));
    planners_.clear();
    map_changed_ = true;
    char buf[160];
    std::snprintf(buf, sizeof buf, "map accepted: %d x %d cells at %.3f m", map_->grid.width(),
                  map_->grid.height(), map_->grid.resolution());
    publish_status("map", cfg_.robot_id, StatusCode::kAccepted, buf);
  });
}

void PlannerNode::take_poses() {
  auto use = [&](const std_msgs_msg_dds__Header_& h, const geometry_msgs_msg_dds__Pose_& p) {
    std::string err;
    if (!frame_matches(h.frame_id, cfg_.frame_id)) {
      publish_status("pose", cfg_.robot_id, StatusCode::kInvalidInput,
                     "robot pose in unknown frame '" + clip_text(h.frame_id) + "'");
      return;
    }
    auto pose = pose_from_msg(p, &err);
    if (!pose) {
      publish_status("pose", cfg_.robot_id, StatusCode::kInvalidInput, "robot pose: " + err);
      return;
    }
    robot_pose_ = *pose;
  };
  if (cfg_.robot_pose_type == PoseType::kPoseStamped) {
    take_each<geometry_msgs_msg_dds__PoseStamped_>(pose_reader_,
                                                   [&](const auto& m) { use(m.header, m.pose); });
  } else {
    take_each<geometry_msgs_msg_dds__PoseWithCovarianceStamped_>(
        pose_reader_, [&](const auto& m) { use(m.header, m.pose.pose); });
  }
}

void PlannerNode::take_goals() {
  take_each<geometry_msgs_msg_dds__PoseStamped_>(goal_reader_, [&](const auto& m) {
    char id[64];
    std::snprintf(id, sizeof id, "goal_pose/%d.%09u", m.header.stamp.sec, m.header.stamp.nanosec);
    if (!frame_matches(m.header.frame_id, cfg_.frame_id)) {
      publish_status(id, cfg_.robot_id, StatusCode::kInvalidInput,
                     "goal in unknown frame '" + clip_text(m.header.frame_id) + "' (expected '" +
                         cfg_.frame_id + "')");
      return;
    }
    std::string err;
    auto goal = pose_from_msg(m.pose, &err);
    if (!goal) {
      publish_status(id, cfg_.robot_id, StatusCode::kInvalidInput, "goal: " + err);
      return;
    }
    Request rq;
    rq.id = id;
    rq.robot = cfg_.robot_id;
    rq.source = "goal_pose";
    rq.goal = *goal;
    rq.received = std::chrono::steady_clock::now();
    pending_.push_back(rq);
  });
}

void PlannerNode::take_requests() {
  take_each<ffrs_msgs_msg_dds__PlanRequest_>(request_reader_, [&](const auto& m) {
    RequestRejection rej;
    const auto f = request_from_msg(m, cfg_.frame_id, &rej);
    if (!f) {
      publish_status(
          rej.request_id.empty() ? "request/" + std::to_string(++counter_) : rej.request_id,
          rej.robot_id.empty() ? cfg_.robot_id : rej.robot_id, StatusCode::kInvalidInput,
          rej.reason);
      return;
    }
    Request rq;
    rq.id = f->request_id.empty() ? "request/" + std::to_string(++counter_) : f->request_id;
    rq.robot = f->robot_id.empty() ? cfg_.robot_id : f->robot_id;
    rq.source = "plan_request";
    rq.smoother = f->smoother;
    rq.time_budget = f->time_budget;
    rq.goal = f->goal;
    rq.has_start = f->has_start;
    rq.start = f->start;
    rq.received = std::chrono::steady_clock::now();
    pending_.push_back(rq);
  });
}

bool PlannerNode::superseded(const Request& rq) {
  bool newer = false;
  for (const Request& later : pending_) newer = newer || later.robot == rq.robot;
  if (newer)
    publish_status(rq.id, rq.robot, StatusCode::kSuperseded,
                   "superseded by a newer request for robot '" + rq.robot + "'");
  return newer;
}

void PlannerNode::serve_pending() {
  while (!pending_.empty()) {
    Request rq = pending_.front();
    pending_.pop_front();
    if (!superseded(rq)) plan_one(rq);
  }
}

dds_duration_t PlannerNode::hold_without_map() {
  const auto now = std::chrono::steady_clock::now();
  const auto wait = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(cfg_.map_wait));
  std::deque<Request> held;
  auto next = std::chrono::steady_clock::time_point::max();
  while (!pending_.empty()) {
    Request rq = std::move(pending_.front());
    pending_.pop_front();
    if (superseded(rq)) {
      continue;
    } else if (now - rq.received >= wait) {
      char why[64];
      std::snprintf(why, sizeof why, " (waited %.1f s)", cfg_.map_wait);
      publish_status(
          rq.id, rq.robot, StatusCode::kNoMap,
          "no map received yet on " + ros_topic(cfg_.topic_prefix, cfg_.topics.map) + why);
    } else {
      next = std::min(next, rq.received + wait);
      held.push_back(std::move(rq));
    }
  }
  pending_ = std::move(held);
  if (pending_.empty()) return DDS_INFINITY;
  const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(next - now).count();
  return std::max<dds_duration_t>(left, DDS_MSECS(1));
}

bool PlannerNode::cancel_requested(const std::string& robot) {
  // Polled by the search: newer input for this robot, or a new map, pre-empts the plan. The
  // samples are only peeked at; the main loop takes every state, so none is lost.
  if (any_unread<nav_msgs_msg_dds__OccupancyGrid_>(map_reader_, [](const auto&) { return true; })) {
    map_changed_ = true;
    return true;
  }
  if (robot == cfg_.robot_id && any_unread<geometry_msgs_msg_dds__PoseStamped_>(
                                    goal_reader_, [](const auto&) { return true; }))
    return true;
  return any_unread<ffrs_msgs_msg_dds__PlanRequest_>(request_reader_, [&](const auto& m) {
    return (str(m.robot_id).empty() ? cfg_.robot_id : str(m.robot_id)) == robot;
  });
}

Planner* PlannerNode::planner_for(const std::string& smoother, std::string* err) {
  const std::string mode = smoother.empty() ? to_string(cfg_.planner.smoother.mode) : smoother;
  auto it = planners_.find(mode);
  if (it != planners_.end()) return it->second.get();
  PlannerParams p = cfg_.planner;
  if (!parse_smoother_mode(mode, &p.smoother.mode)) {
    *err = "unknown smoother '" + mode + "'";
    return nullptr;
  }
  auto pl = std::make_unique<Planner>(map_, p);
  Planner* raw = pl.get();
  planners_[mode] = std::move(pl);
  return raw;
}

void PlannerNode::plan_one(const Request& rq) {
  if (!map_) {  // defensive: requests are served only once a map is held
    publish_status(rq.id, rq.robot, StatusCode::kNoMap,
                   "no map received yet on " + ros_topic(cfg_.topic_prefix, cfg_.topics.map));
    return;
  }
  Pose2D start = rq.start;
  if (!rq.has_start) {
    if (rq.robot != cfg_.robot_id || !robot_pose_) {
      publish_status(rq.id, rq.robot, StatusCode::kInvalidInput,
                     "no start given and no pose received for robot '" + rq.robot + "' on " +
                         ros_topic(cfg_.topic_prefix, cfg_.topics.robot_pose));
      return;
    }
    start = *robot_pose_;
  }
  for (int attempt = 0; attempt < 3; ++attempt) {
    std::string err;
    Planner* planner = planner_for(rq.smoother, &err);
    if (!planner) {
      publish_status(rq.id, rq.robot, StatusCode::kInvalidInput, err);
      return;
    }
    map_changed_ = false;
    const PlanResult r = planner->plan(
        start, rq.goal, [this, &rq] { return cancel_requested(rq.robot); }, rq.time_budget);
    // A map that arrived while planning (even after the last cancel poll of a short search)
    // invalidates the result: plan again on the new map.
    if ((r.status == PlanStatus::kCancelled && map_changed_) ||
        any_unread<nav_msgs_msg_dds__OccupancyGrid_>(map_reader_,
                                                     [](const auto&) { return true; })) {
      take_maps();
      if (!map_) return;
      continue;
    }
    if (r.status == PlanStatus::kCancelled) {
      publish_status(rq.id, rq.robot, StatusCode::kSuperseded,
                     "pre-empted by a newer request for robot '" + rq.robot + "'", &r);
      return;
    }
    if (r.status == PlanStatus::kOk && r.path.size() >= 2) {
      int32_t sec;
      uint32_t nsec;
      now(&sec, &nsec);
      std::vector<geometry_msgs_msg_dds__PoseStamped_> storage;
      nav_msgs_msg_dds__Path_ msg;
      path_to_msg(r.path, cfg_.frame_id.c_str(), sec, nsec, &storage, &msg);
      const dds_return_t rc = dds_write(plan_writer_, &msg);
      if (rc < 0) {
        publish_status(rq.id, rq.robot, StatusCode::kWriteFailed,
                       std::string("writing the path failed: ") + dds_strretcode(rc), &r);
        return;
      }
    }
    publish_status(rq.id, rq.robot, status_code(r.status), r.reason, &r);
    return;
  }
  publish_status(rq.id, rq.robot, StatusCode::kTimeout, "the map kept changing while planning");
}

void PlannerNode::publish_status(const std::string& id, const std::string& robot, StatusCode code,
                                 const std::string& reason, const PlanResult* r) {
  ffrs_msgs_msg_dds__PlanStatus_ st{};
  int32_t sec;
  uint32_t nsec;
  now(&sec, &nsec);
  st.header.stamp.sec = sec;
  st.header.stamp.nanosec = nsec;
  st.header.frame_id = const_cast<char*>(cfg_.frame_id.c_str());
  st.request_id = const_cast<char*>(id.c_str());
  st.robot_id = const_cast<char*>(robot.c_str());
  st.status = static_cast<uint8_t>(code);
  st.status_name = const_cast<char*>(to_string(code));
  st.reason = const_cast<char*>(reason.c_str());
  if (r) {
    st.search_ms = r->search_ms;
    st.smooth_ms = r->smooth_ms;
    st.total_ms = r->total_ms;
    st.length = r->length;
    st.max_curvature = std::max(r->validation.max_kappa, r->validation.max_menger);
    st.goal_heading_error = r->validation.goal_heading_error;
    st.points = static_cast<uint32_t>(r->path.size());
  }
  const dds_return_t rc = dds_write(status_writer_, &st);
  if (rc < 0) std::fprintf(stderr, "ffrs_planner: writing status: %s\n", dds_strretcode(rc));
  std::fprintf(stderr, "ffrs_planner: [%s] %s %s%s%s\n", id.c_str(), robot.c_str(), to_string(code),
               reason.empty() ? "" : ": ", reason.c_str());
}

}  // namespace ffrs::dds
