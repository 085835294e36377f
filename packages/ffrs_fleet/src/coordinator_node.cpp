#include "ffrs_fleet/coordinator_node.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "ffrs_dds/convert.hpp"
#include "ffrs_dds/yaml_fields.hpp"
#include "ffrs_msgs/msg/Mission.h"
#include "ffrs_msgs/msg/MissionStatus.h"
#include "ffrs_msgs/msg/Schedule.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Path.h"

namespace ffrs::fleet {

using coordinator::MissionPlan;
using coordinator::MissionRequest;
using coordinator::MissionState;

bool parse_coordinator_config(const std::string& yaml_text, CoordinatorConfig* cfg,
                              std::string* error) {
  using namespace dds::yaml;
  auto& m = cfg->mission;
  auto& t = cfg->topics;
  const std::map<std::string, Setter> security_f{{"keystore", text(&cfg->security.keystore)},
                                                 {"identity", text(&cfg->security.identity)}};
  const std::map<std::string, Setter> dds_f{{"domain_id", number(&cfg->domain_id)},
                                            {"topic_prefix", text(&cfg->topic_prefix)},
                                            {"security", section(&security_f)}};
  const std::map<std::string, Setter> topic_f{
      {"mission", text(&t.mission)},           {"mission_status", text(&t.mission_status)},
      {"schedule", text(&t.schedule)},         {"map", text(&t.map)},
      {"shooter_pose", text(&t.shooter_pose)}, {"hose_pose", text(&t.hose_pose)},
      {"shooter_plan", text(&t.shooter_plan)}, {"hose_plan", text(&t.hose_plan)},
      {"rollback_plan", text(&t.rollback_plan)}, {"laid_hose", text(&t.laid_hose)}};
  auto robot_f = [](RobotModel* r) {
    return std::map<std::string, Setter>{{"length", number(&r->footprint.length)},
                                         {"width", number(&r->footprint.width)},
                                         {"rear_overhang", number(&r->footprint.rear_overhang)},
                                         {"kappa_max", number(&r->kappa_max)}};
  };
  const auto shooter_f = robot_f(&m.shooter_robot);
  const auto hose_f = robot_f(&m.hose_robot);
  const std::map<std::string, Setter> mission_f{
      {"hose_end_slack", number(&m.hose_end_slack)},
      {"source_tolerance", number(&m.source_tolerance)},
      {"source_headings", number(&m.source_headings)},
      {"gap_margin", number(&m.gap_margin)},
      {"robot_clearance", number(&m.robot_clearance)},
      {"schedule_dt", number(&m.schedule_dt)},
      {"mission_time_budget", number(&m.mission_time_budget)},
      {"rollback_time_budget", number(&m.rollback_time_budget)}};
  const std::map<std::string, Setter> top{
      {"dds", section(&dds_f)},          {"topics", section(&topic_f)},
      {"frame_id", text(&cfg->frame_id)}, {"shooter", section(&shooter_f)},
      {"hose", section(&hose_f)},        {"mission", section(&mission_f)}};
  std::string err;
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    if (!root.IsNull() && !read_map(root, "", top, &err)) {
      *error = err;
      return false;
    }
  } catch (const YAML::Exception& e) {
    *error = std::string("YAML syntax: ") + e.what();
    return false;
  }
  if (cfg->domain_id < 0 || cfg->domain_id > 232) {
    *error = "key 'dds.domain_id': must be in [0, 232]";
    return false;
  }
  if (!dds::validate_security_config(cfg->security, "dds.security", error)) return false;
  const std::pair<const char*, const std::string*> names[] = {
      {"topics.mission", &t.mission},           {"topics.mission_status", &t.mission_status},
      {"topics.schedule", &t.schedule},         {"topics.map", &t.map},
      {"topics.shooter_pose", &t.shooter_pose}, {"topics.hose_pose", &t.hose_pose},
      {"topics.shooter_plan", &t.shooter_plan}, {"topics.hose_plan", &t.hose_plan},
      {"topics.rollback_plan", &t.rollback_plan}, {"topics.laid_hose", &t.laid_hose}};
  for (const auto& [key, val] : names) {
    if (!valid_topic_name(*val)) {
      *error = std::string("key '") + key + "': '" + *val + "' is not a valid topic name";
      return false;
    }
  }
  for (const auto& [name, robot] : {std::pair<const char*, const RobotModel*>{"shooter", &m.shooter_robot},
                                    {"hose", &m.hose_robot}}) {
    std::string rerr;
    if (!validate(*robot, &rerr)) {
      *error = "key '" + std::string(name) + "." + rerr.substr(6) ;
      const auto sp = error->find(' ', 5);
      if (sp != std::string::npos) error->insert(sp, "'");
      return false;
    }
  }
  std::string merr;
  if (!coordinator::validate(m, &merr)) {
    *error = "mission: " + merr;
    return false;
  }
  return true;
}

bool load_coordinator_config(const std::string& path, CoordinatorConfig* cfg, std::string* error) {
  return dds::yaml::load_file(
      path, [cfg](const std::string& text, std::string* err) {
        return parse_coordinator_config(text, cfg, err);
      },
      error);
}

namespace {

std::string str(const char* s) { return s ? std::string(s) : std::string(); }

dds::QosSpec latched(int depth) { return {true, true, depth}; }

}  // namespace

CoordinatorNode::CoordinatorNode(const CoordinatorConfig& cfg)
    : cfg_(cfg), participant_(static_cast<dds_domainid_t>(cfg.domain_id), cfg.security) {
  using dds::Profile;
  using dds::ros_topic;
  const std::string& pre = cfg_.topic_prefix;
  const auto& t = cfg_.topics;
  mission_r_ = participant_.reader(&ffrs_msgs_msg_dds__Mission__desc, ros_topic(pre, t.mission),
                                   Profile::kCommand);
  map_r_ = participant_.reader(&nav_msgs_msg_dds__OccupancyGrid__desc, ros_topic(pre, t.map),
                               Profile::kMap);
  shooter_pose_r_ = participant_.reader(&geometry_msgs_msg_dds__PoseStamped__desc,
                                        ros_topic(pre, t.shooter_pose), Profile::kPose);
  hose_pose_r_ = participant_.reader(&geometry_msgs_msg_dds__PoseStamped__desc,
                                     ros_topic(pre, t.hose_pose), Profile::kPose);
  status_w_ = participant_.writer(&ffrs_msgs_msg_dds__MissionStatus__desc,
                                  ros_topic(pre, t.mission_status), latched(16));
  schedule_w_ = participant_.writer(&ffrs_msgs_msg_dds__Schedule__desc,
                                    ros_topic(pre, t.schedule), latched(1));
  shooter_plan_w_ = participant_.writer(&nav_msgs_msg_dds__Path__desc,
                                        ros_topic(pre, t.shooter_plan), latched(1));
  hose_plan_w_ =
      participant_.writer(&nav_msgs_msg_dds__Path__desc, ros_topic(pre, t.hose_plan), latched(1));
  rollback_w_ = participant_.writer(&nav_msgs_msg_dds__Path__desc,
                                    ros_topic(pre, t.rollback_plan), latched(1));
  laid_w_ =
      participant_.writer(&nav_msgs_msg_dds__Path__desc, ros_topic(pre, t.laid_hose), latched(1));
  waitset_ = dds::check(dds_create_waitset(participant_.get()), "dds_create_waitset");
  guard_ = dds::check(dds_create_guardcondition(participant_.get()), "dds_create_guardcondition");
  dds::check(dds_waitset_attach(waitset_, guard_, 0), "attach guard");
  for (dds_entity_t r : {mission_r_, map_r_, shooter_pose_r_, hose_pose_r_}) {
    const dds_entity_t rc = dds::check(dds_create_readcondition(r, DDS_ANY_STATE), "readcondition");
    dds::check(dds_waitset_attach(waitset_, rc, r), "attach read condition");
  }
}

CoordinatorNode::~CoordinatorNode() = default;

int CoordinatorNode::run() {
  std::fprintf(stderr, "ffrs_coordinator: domain %d, missions on rt/%s%s\n", cfg_.domain_id,
               cfg_.topic_prefix.c_str(), cfg_.topics.mission.c_str());
  while (true) {
    const dds_return_t n = dds_waitset_wait(waitset_, nullptr, 0, DDS_INFINITY);
    if (n < 0) return 1;
    bool stop = false;
    dds_read_guardcondition(guard_, &stop);
    if (stop) break;
    take_inputs();
  }
  std::fprintf(stderr, "ffrs_coordinator: shutting down\n");
  return 0;
}

void CoordinatorNode::take_inputs() {
  dds::take_each<nav_msgs_msg_dds__OccupancyGrid_>(map_r_, [&](const auto& m) {
    std::string err;
    auto grid = dds::grid_from_msg(m, cfg_.map_limits, &err);
    if (!grid) {
      std::fprintf(stderr, "ffrs_coordinator: map rejected: %s\n", err.c_str());
      return;
    }
    map_ = std::make_shared<const MapContext>(std::move(*grid));
    planner_ = std::make_unique<coordinator::MissionPlanner>(map_, cfg_.mission);
  });
  auto pose_of = [&](const geometry_msgs_msg_dds__PoseStamped_& m, std::optional<Pose2D>* out,
                     const char* who) {
    std::string err;
    auto p = dds::pose_from_msg(m.pose, &err);
    if (!p || !(str(m.header.frame_id).empty() || str(m.header.frame_id) == cfg_.frame_id)) {
      std::fprintf(stderr, "ffrs_coordinator: %s pose rejected: %s\n", who,
                   p ? "unknown frame" : err.c_str());
      return;
    }
    *out = *p;
  };
  dds::take_each<geometry_msgs_msg_dds__PoseStamped_>(
      shooter_pose_r_, [&](const auto& m) { pose_of(m, &shooter_pose_, "shooter"); });
  dds::take_each<geometry_msgs_msg_dds__PoseStamped_>(
      hose_pose_r_, [&](const auto& m) { pose_of(m, &hose_pose_, "hose"); });
  // Missions: only the newest is planned; every older one is superseded.
  std::vector<std::pair<std::string, ffrs_msgs_msg_dds__Mission_>> missions;
  std::vector<std::string> ids;
  dds::take_each<ffrs_msgs_msg_dds__Mission_>(mission_r_, [&](const auto& m) {
    ids.push_back(str(m.mission_id));
    missions.emplace_back(ids.back(), m);
    missions.back().second.mission_id = nullptr;  // strings are not kept past the loan
    missions.back().second.shooter_id = missions.back().second.hose_id = nullptr;
    missions.back().second.target.header.frame_id = nullptr;
    missions.back().second.water_source.header.frame_id = nullptr;
  });
  for (std::size_t k = 0; k + 1 < missions.size(); ++k)
    publish_status(missions[k].first, MissionState::kSuperseded, "superseded by a newer mission");
  if (!missions.empty()) {
    missions.back().second.mission_id = ids.back().data();
    handle_mission(&missions.back().second);
  }
}

bool CoordinatorNode::newer_mission_waiting() {
  return dds::any_unread<ffrs_msgs_msg_dds__Mission_>(mission_r_, [](const auto&) { return true; });
}

void CoordinatorNode::handle_mission(const void* msg) {
  const auto& m = *static_cast<const ffrs_msgs_msg_dds__Mission_*>(msg);
  const std::string id = str(m.mission_id).empty() ? "mission" : str(m.mission_id);
  if (!current_mission_.empty() && current_mission_ != id)
    publish_status(current_mission_, MissionState::kSuperseded, "superseded by mission " + id);
  current_mission_.clear();
  publish_status(id, MissionState::kAccepted, "");
  if (!map_ || !planner_) {
    publish_status(id, MissionState::kRejected, "no map received yet");
    return;
  }
  if (!shooter_pose_ || !hose_pose_) {
    publish_status(id, MissionState::kRejected,
                   std::string("no pose received yet for the ") +
                       (!shooter_pose_ ? "water-shooting robot" : "hose-extension robot"));
    return;
  }
  std::string err;
  auto target = dds::pose_from_msg(m.target.pose, &err);
  if (!target) {
    publish_status(id, MissionState::kRejected, "target: " + err);
    return;
  }
  const auto& wp = m.water_source.pose;
  if (!std::isfinite(wp.position.x) || !std::isfinite(wp.position.y)) {
    publish_status(id, MissionState::kRejected, "water source position is not finite");
    return;
  }
  MissionRequest rq;
  rq.mission_id = id;
  rq.shooter_pose = *shooter_pose_;
  rq.hose_pose = *hose_pose_;
  rq.target = *target;
  rq.water_source = {wp.position.x, wp.position.y};
  if (m.water_source_has_heading) {
    auto src = dds::pose_from_msg(wp, &err);
    if (!src) {
      publish_status(id, MissionState::kRejected, "water source: " + err);
      return;
    }
    rq.water_source_has_heading = true;
    rq.water_source_yaw = src->yaw;
  }
  if (m.hose_length > 0) rq.hose_length = m.hose_length;
  if (m.gap_min > 0) rq.gap_min = m.gap_min;
  if (m.gap_max > 0) rq.gap_max = m.gap_max;
  if (m.shooter_speed > 0) rq.shooter_speed = m.shooter_speed;
  if (m.hose_speed > 0) rq.hose_speed = m.hose_speed;
  publish_status(id, MissionState::kPlanning, "");
  const MissionPlan plan = planner_->plan(rq, [this] { return newer_mission_waiting(); });
  if (plan.state != MissionState::kPlanned) {
    publish_status(id, plan.rejection == coordinator::Rejection::kCancelled
                           ? MissionState::kSuperseded
                           : MissionState::kRejected,
                   plan.reason, &plan);
    return;
  }
  int32_t sec;
  uint32_t nsec;
  dds::now(&sec, &nsec);
  auto write_path = [&](dds_entity_t w, const Path& p) {
    std::vector<geometry_msgs_msg_dds__PoseStamped_> storage;
    nav_msgs_msg_dds__Path_ msg;
    dds::path_to_msg(p, cfg_.frame_id.c_str(), sec, nsec, &storage, &msg);
    dds_write(w, &msg);
  };
  write_path(shooter_plan_w_, plan.shooter_route);
  write_path(hose_plan_w_, plan.hose_route);
  write_path(rollback_w_, plan.rollback_route);
  write_path(laid_w_, plan.laid_hose.points);
  std::vector<ffrs_msgs_msg_dds__ScheduleSample_> samples;
  for (const auto& s : plan.schedule.samples) samples.push_back({s.t, s.s_shooter, s.s_hose, s.gap});
  ffrs_msgs_msg_dds__Schedule_ sch{};
  sch.header.stamp.sec = sec;
  sch.header.stamp.nanosec = nsec;
  sch.header.frame_id = const_cast<char*>(cfg_.frame_id.c_str());
  sch.mission_id = const_cast<char*>(id.c_str());
  sch.hose_start_delay = plan.schedule.hose_start_delay;
  sch.samples._buffer = samples.data();
  sch.samples._length = sch.samples._maximum = static_cast<uint32_t>(samples.size());
  sch.samples._release = false;
  dds_write(schedule_w_, &sch);
  current_mission_ = id;
  publish_status(id, MissionState::kPlanned, "", &plan);
}

void CoordinatorNode::publish_status(const std::string& id, MissionState state,
                                     const std::string& reason, const MissionPlan* plan) {
  ffrs_msgs_msg_dds__MissionStatus_ st{};
  dds::now(&st.header.stamp.sec, &st.header.stamp.nanosec);
  st.header.frame_id = const_cast<char*>(cfg_.frame_id.c_str());
  st.mission_id = const_cast<char*>(id.c_str());
  st.state = static_cast<uint8_t>(state);
  st.state_name = const_cast<char*>(coordinator::to_string(state));
  st.reason = const_cast<char*>(reason.c_str());
  if (plan) {
    st.plan_ms = plan->timing.total_ms;
    st.shooter_length = plan->shooter_length;
    st.hose_length_route = plan->hose_route_length;
    st.rollback_length = plan->rollback_length;
    st.hose_used = plan->hose_used;
  }
  dds_write(status_w_, &st);
  std::fprintf(stderr, "ffrs_coordinator: [%s] %s%s%s\n", id.c_str(),
               coordinator::to_string(state), reason.empty() ? "" : ": ", reason.c_str());
}

}  // namespace ffrs::fleet
