#include "ffrs_fleet/coordinator_node.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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
                                            {"map_wait", number(&cfg->map_wait)},
                                            {"security", section(&security_f)}};
  const std::map<std::string, Setter> topic_f{{"mission", text(&t.mission)},
                                              {"mission_status", text(&t.mission_status)},
                                              {"schedule", text(&t.schedule)},
                                              {"map", text(&t.map)},
                                              {"shooter_pose", text(&t.shooter_pose)},
                                              {"hose_pose", text(&t.hose_pose)},
                                              {"shooter_plan", text(&t.shooter_plan)},
                                              {"hose_plan", text(&t.hose_plan)},
                                              {"rollback_plan", text(&t.rollback_plan)},
                                              {"laid_hose", text(&t.laid_hose)}};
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
  const std::map<std::string, Setter> top{{"dds", section(&dds_f)},
                                          {"topics", section(&topic_f)},
                                          {"frame_id", text(&cfg->frame_id)},
                                          {"shooter", section(&shooter_f)},
                                          {"hose", section(&hose_f)},
                                          {"mission", section(&mission_f)},
                                          {"state_file", text(&cfg->state_file)}};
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
  if (!(cfg->map_wait >= 0 && cfg->map_wait <= 600)) {
    *error = "key 'dds.map_wait': must be in [0, 600] s";
    return false;
  }
  if (!dds::validate_security_config(cfg->security, "dds.security", error)) return false;
  const std::pair<const char*, const std::string*> names[] = {
      {"topics.mission", &t.mission},
      {"topics.mission_status", &t.mission_status},
      {"topics.schedule", &t.schedule},
      {"topics.map", &t.map},
      {"topics.shooter_pose", &t.shooter_pose},
      {"topics.hose_pose", &t.hose_pose},
      {"topics.shooter_plan", &t.shooter_plan},
      {"topics.hose_plan", &t.hose_plan},
      {"topics.rollback_plan", &t.rollback_plan},
      {"topics.laid_hose", &t.laid_hose}};
  for (const auto& [key, val] : names) {
    if (!valid_topic_name(*val)) {
      *error = std::string("key '") + key + "': '" + *val + "' is not a valid topic name";
      return false;
    }
  }
  for (const auto& [name, robot] :
       {std::pair<const char*, const RobotModel*>{"shooter", &m.shooter_robot},
        {"hose", &m.hose_robot}}) {
    std::string rerr;
    if (!validate(*robot, &rerr)) {
      *error = "key '" + std::string(name) + "." + rerr.substr(6);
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
      path,
      [cfg](const std::string& text, std::string* err) {
        return parse_coordinator_config(text, cfg, err);
      },
      error);
}

namespace {

constexpr const char* kStateMagic = "ffrs_coordinator_state 1";
/// [bytes] longest mission id accepted (ids are echoed in statuses and stored in the state).
constexpr std::size_t kMaxMissionIdLength = 256;

std::string hex(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

void write_path_block(std::ostringstream& os, const char* name, const Path& p) {
  os << "path " << name << ' ' << p.size() << '\n';
  for (const Pose2D& q : p) os << hex(q.x) << ' ' << hex(q.y) << ' ' << hex(q.yaw) << '\n';
}

bool read_double(std::istream& is, double* v) {
  std::string t;
  if (!(is >> t)) return false;
  char* end = nullptr;
  *v = std::strtod(t.c_str(), &end);
  return end && *end == '\0' && std::isfinite(*v);
}

}  // namespace

bool save_published_plan(const std::string& path, const PublishedPlan& plan, std::string* error) {
  std::ostringstream os;
  os << kStateMagic << '\n'
     << "mission " << plan.mission_id << '\n'
     << "current " << (plan.current ? 1 : 0) << '\n'
     << "stamp " << plan.sec << ' ' << plan.nanosec << '\n'
     << "figures " << hex(plan.plan_ms) << ' ' << hex(plan.shooter_length) << ' '
     << hex(plan.hose_route_length) << ' ' << hex(plan.rollback_length) << ' '
     << hex(plan.hose_used) << '\n';
  write_path_block(os, "shooter", plan.shooter);
  write_path_block(os, "hose", plan.hose);
  write_path_block(os, "rollback", plan.rollback);
  write_path_block(os, "laid_hose", plan.laid_hose);
  os << "schedule " << hex(plan.hose_start_delay) << ' ' << plan.schedule.size() << '\n';
  for (const auto& q : plan.schedule)
    os << hex(q.t) << ' ' << hex(q.s_shooter) << ' ' << hex(q.s_hose) << ' ' << hex(q.gap) << '\n';
  os << "end\n";
  const std::string text = os.str();
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = "cannot write '" + tmp + "': " + std::strerror(errno);
    return false;
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      *error = "cannot write '" + tmp + "': " + std::strerror(errno);
      ::close(fd);
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!synced || std::rename(tmp.c_str(), path.c_str()) != 0) {
    *error = "cannot replace '" + path + "': " + std::strerror(errno);
    return false;
  }
  return true;
}

std::optional<PublishedPlan> load_published_plan(const std::string& path, std::string* error) {
  std::ifstream f(path);
  auto fail = [&](const std::string& why) -> std::optional<PublishedPlan> {
    *error = "state file '" + path + "': " + why;
    return std::nullopt;
  };
  if (!f) return fail("cannot be read");
  std::string line;
  if (!std::getline(f, line) || line != kStateMagic) return fail("not an ffrs coordinator state");
  PublishedPlan p;
  if (!std::getline(f, line) || line.rfind("mission ", 0) != 0) return fail("no mission line");
  p.mission_id = line.substr(8);
  if (p.mission_id.empty() || p.mission_id.size() > kMaxMissionIdLength)
    return fail("bad mission id");
  std::string key;
  int current = 0;
  if (!(f >> key >> current) || key != "current") return fail("no current line");
  p.current = current != 0;
  if (!(f >> key >> p.sec >> p.nanosec) || key != "stamp") return fail("no stamp line");
  if (!(f >> key) || key != "figures" || !read_double(f, &p.plan_ms) ||
      !read_double(f, &p.shooter_length) || !read_double(f, &p.hose_route_length) ||
      !read_double(f, &p.rollback_length) || !read_double(f, &p.hose_used))
    return fail("bad figures line");
  constexpr std::size_t kMaxPoints = 10'000'000;
  for (auto [name, out] :
       {std::pair{"shooter", &p.shooter}, std::pair{"hose", &p.hose},
        std::pair{"rollback", &p.rollback}, std::pair{"laid_hose", &p.laid_hose}}) {
    std::string which;
    std::size_t n = 0;
    if (!(f >> key >> which >> n) || key != "path" || which != name || n > kMaxPoints)
      return fail(std::string("bad header of path ") + name);
    out->resize(n);
    for (Pose2D& q : *out)
      if (!read_double(f, &q.x) || !read_double(f, &q.y) || !read_double(f, &q.yaw))
        return fail(std::string("bad pose in path ") + name);
  }
  std::size_t n = 0;
  if (!(f >> key) || key != "schedule" || !read_double(f, &p.hose_start_delay) || !(f >> n) ||
      n > kMaxPoints)
    return fail("bad schedule header");
  p.schedule.resize(n);
  for (auto& q : p.schedule)
    if (!read_double(f, &q.t) || !read_double(f, &q.s_shooter) || !read_double(f, &q.s_hose) ||
        !read_double(f, &q.gap))
      return fail("bad schedule sample");
  if (!(f >> key) || key != "end") return fail("truncated (no end line)");
  return p;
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
  schedule_w_ = participant_.writer(&ffrs_msgs_msg_dds__Schedule__desc, ros_topic(pre, t.schedule),
                                    latched(1));
  shooter_plan_w_ = participant_.writer(&nav_msgs_msg_dds__Path__desc,
                                        ros_topic(pre, t.shooter_plan), latched(1));
  hose_plan_w_ =
      participant_.writer(&nav_msgs_msg_dds__Path__desc, ros_topic(pre, t.hose_plan), latched(1));
  rollback_w_ = participant_.writer(&nav_msgs_msg_dds__Path__desc, ros_topic(pre, t.rollback_plan),
                                    latched(1));
  laid_w_ =
      participant_.writer(&nav_msgs_msg_dds__Path__desc, ros_topic(pre, t.laid_hose), latched(1));
  waitset_ = dds::check(dds_create_waitset(participant_.get()), "dds_create_waitset");
  guard_ = dds::check(dds_create_guardcondition(participant_.get()), "dds_create_guardcondition");
  dds::check(dds_waitset_attach(waitset_, guard_, 0), "attach guard");
  for (dds_entity_t r : {mission_r_, map_r_, shooter_pose_r_, hose_pose_r_}) {
    const dds_entity_t rc = dds::check(dds_create_readcondition(r, DDS_ANY_STATE), "readcondition");
    dds::check(dds_waitset_attach(waitset_, rc, r), "attach read condition");
  }
  restore_state();
}

CoordinatorNode::~CoordinatorNode() = default;

void CoordinatorNode::restore_state() {
  if (cfg_.state_file.empty()) return;
  if (::access(cfg_.state_file.c_str(), F_OK) != 0) {
    std::fprintf(stderr, "ffrs_coordinator: no state file '%s' yet: starting without a plan\n",
                 cfg_.state_file.c_str());
    return;
  }
  std::string err;
  auto p = load_published_plan(cfg_.state_file, &err);
  if (!p) {
    std::fprintf(stderr, "ffrs_coordinator: %s; ignored, starting without a plan\n", err.c_str());
    return;
  }
  published_ = std::move(*p);
  const std::string failed = publish_plan(*published_);
  if (!failed.empty())
    std::fprintf(stderr, "ffrs_coordinator: republishing the restored plan: %s\n", failed.c_str());
  if (published_->current) current_mission_ = published_->mission_id;
  publish_status(published_->mission_id,
                 published_->current ? MissionState::kPlanned : MissionState::kSuperseded,
                 "restored from the state file after a restart", &*published_);
}

void CoordinatorNode::save_state() {
  if (cfg_.state_file.empty() || !published_) return;
  std::string err;
  if (!save_published_plan(cfg_.state_file, *published_, &err))
    std::fprintf(stderr, "ffrs_coordinator: state not saved: %s\n", err.c_str());
}

std::string CoordinatorNode::publish_plan(const PublishedPlan& p) {
  std::string failed;  // the first write that failed, with DDS's reason
  auto write_path = [&](dds_entity_t w, const Path& path, const char* what) {
    std::vector<geometry_msgs_msg_dds__PoseStamped_> storage;
    nav_msgs_msg_dds__Path_ msg;
    dds::path_to_msg(path, cfg_.frame_id.c_str(), p.sec, p.nanosec, &storage, &msg);
    const dds_return_t rc = dds_write(w, &msg);
    if (rc < 0 && failed.empty()) failed = std::string(what) + ": " + dds_strretcode(rc);
  };
  write_path(shooter_plan_w_, p.shooter, "shooter route");
  write_path(hose_plan_w_, p.hose, "hose robot route");
  write_path(rollback_w_, p.rollback, "rollback");
  write_path(laid_w_, p.laid_hose, "laid hose");
  std::vector<ffrs_msgs_msg_dds__ScheduleSample_> samples;
  for (const auto& s : p.schedule) samples.push_back({s.t, s.s_shooter, s.s_hose, s.gap});
  ffrs_msgs_msg_dds__Schedule_ sch{};
  sch.header.stamp.sec = p.sec;
  sch.header.stamp.nanosec = p.nanosec;
  sch.header.frame_id = const_cast<char*>(cfg_.frame_id.c_str());
  sch.mission_id = const_cast<char*>(p.mission_id.c_str());
  sch.hose_start_delay = p.hose_start_delay;
  sch.samples._buffer = samples.data();
  sch.samples._length = sch.samples._maximum = static_cast<uint32_t>(samples.size());
  sch.samples._release = false;
  const dds_return_t rc = dds_write(schedule_w_, &sch);
  if (rc < 0 && failed.empty()) failed = std::string("schedule: ") + dds_strretcode(rc);
  return failed;
}

int CoordinatorNode::run() {
  std::fprintf(stderr, "ffrs_coordinator: domain %d, missions on rt/%s%s\n", cfg_.domain_id,
               cfg_.topic_prefix.c_str(), cfg_.topics.mission.c_str());
  while (true) {
    const dds_return_t n = dds_waitset_wait(waitset_, nullptr, 0, held_wait());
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
  // A copy of the same mission (a client writing it again) supersedes nothing.
  if (held_ && !missions.empty() && held_->id != ids.back()) {
    publish_status(held_->id, MissionState::kSuperseded, "superseded by a newer mission");
    held_.reset();
  }
  for (std::size_t k = 0; k + 1 < missions.size(); ++k)
    if (missions[k].first != ids.back())
      publish_status(missions[k].first, MissionState::kSuperseded, "superseded by a newer mission");
  if (!missions.empty() && !ready() && cfg_.map_wait > 0) {
    // Held until the map and both poses are in, or map_wait has passed (counted from the
    // first copy of the mission).
    auto msg = std::make_shared<ffrs_msgs_msg_dds__Mission_>(missions.back().second);
    const bool again = held_ && held_->id == ids.back();
    const auto received = again ? held_->received : std::chrono::steady_clock::now();
    held_ = HeldMission{ids.back(), msg, received};
    if (!again) {
      char why[160];
      std::snprintf(
          why, sizeof why, "held for up to %.1f s: waiting for %s", cfg_.map_wait,
          !map_ ? "the map" : (!shooter_pose_ ? "the shooter's pose" : "the hose robot's pose"));
      publish_status(ids.back(), MissionState::kAccepted, why);
    }
    return;
  }
  if (!missions.empty()) {
    missions.back().second.mission_id = ids.back().data();
    handle_mission(&missions.back().second);
    return;
  }
  if (held_ && (ready() || held_wait() == 0)) {
    const HeldMission h = std::move(*held_);
    held_.reset();
    auto* m = static_cast<ffrs_msgs_msg_dds__Mission_*>(h.msg.get());
    m->mission_id = const_cast<char*>(h.id.c_str());
    handle_mission(m);
  }
}

dds_duration_t CoordinatorNode::held_wait() const {
  if (!held_) return DDS_INFINITY;
  const auto end =
      held_->received + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(cfg_.map_wait));
  const auto left = end - std::chrono::steady_clock::now();
  if (left <= std::chrono::steady_clock::duration::zero()) return 0;
  return std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
}

bool CoordinatorNode::newer_mission_waiting() {
  return dds::any_unread<ffrs_msgs_msg_dds__Mission_>(mission_r_, [](const auto&) { return true; });
}

void CoordinatorNode::handle_mission(const void* msg) {
  const auto& m = *static_cast<const ffrs_msgs_msg_dds__Mission_*>(msg);
  const std::string id = str(m.mission_id).empty() ? "mission" : str(m.mission_id);
  if (id.size() > kMaxMissionIdLength || id.find_first_of("\r\n") != std::string::npos) {
    publish_status(id.substr(0, 64) + "...", MissionState::kRejected,
                   "mission_id is " + std::to_string(id.size()) +
                       " bytes or has line breaks; the limit is " +
                       std::to_string(kMaxMissionIdLength) + " bytes on one line");
    return;
  }
  if (published_ && published_->mission_id == id) {
    // Planned before (possibly by this coordinator before a restart): the published plan
    // stands; planning again could publish a different, conflicting plan under the same id.
    if (!current_mission_.empty() && current_mission_ != id)
      publish_status(current_mission_, MissionState::kSuperseded, "superseded by mission " + id);
    current_mission_ = id;
    if (!published_->current) {
      published_->current = true;
      save_state();
    }
    publish_status(id, MissionState::kPlanned,
                   "already planned: the published plan of this mission stands", &*published_);
    return;
  }
  if (!current_mission_.empty() && current_mission_ != id) {
    publish_status(current_mission_, MissionState::kSuperseded, "superseded by mission " + id);
    if (published_ && published_->mission_id == current_mission_) {
      published_->current = false;
      save_state();
    }
  }
  current_mission_.clear();
  publish_status(id, MissionState::kAccepted, "");
  char within[48];
  std::snprintf(within, sizeof within, " (waited %.1f s)", cfg_.map_wait);
  if (!map_ || !planner_) {
    publish_status(
        id, MissionState::kRejected,
        "no map received yet on " + dds::ros_topic(cfg_.topic_prefix, cfg_.topics.map) + within);
    return;
  }
  if (!shooter_pose_ || !hose_pose_) {
    publish_status(id, MissionState::kRejected,
                   std::string("no pose received yet for the ") +
                       (!shooter_pose_ ? "water-shooting robot" : "hose-extension robot") + within);
    return;
  }
  std::string err;
  const auto f = dds::mission_from_msg(m, cfg_.frame_id, &err);
  if (!f) {
    publish_status(id, MissionState::kRejected, err);
    return;
  }
  MissionRequest rq;
  rq.mission_id = id;
  rq.shooter_pose = *shooter_pose_;
  rq.hose_pose = *hose_pose_;
  rq.target = f->target;
  rq.water_source = f->water_source;
  rq.water_source_has_heading = f->water_source_has_heading;
  rq.water_source_yaw = f->water_source_yaw;
  if (f->hose_length > 0) rq.hose_length = f->hose_length;
  if (f->gap_min > 0) rq.gap_min = f->gap_min;
  if (f->gap_max > 0) rq.gap_max = f->gap_max;
  if (f->shooter_speed > 0) rq.shooter_speed = f->shooter_speed;
  if (f->hose_speed > 0) rq.hose_speed = f->hose_speed;
  publish_status(id, MissionState::kPlanning, "");
  const MissionPlan plan = planner_->plan(rq, [this] { return newer_mission_waiting(); });
  if (plan.state != MissionState::kPlanned) {
    PublishedPlan figures;  // the status carries the figures of the attempt
    figures.plan_ms = plan.timing.total_ms;
    figures.shooter_length = plan.shooter_length;
    figures.hose_route_length = plan.hose_route_length;
    figures.rollback_length = plan.rollback_length;
    figures.hose_used = plan.hose_used;
    publish_status(id,
                   plan.rejection == coordinator::Rejection::kCancelled ? MissionState::kSuperseded
                                                                        : MissionState::kRejected,
                   plan.reason, &figures);
    return;
  }
  PublishedPlan pub;
  pub.mission_id = id;
  dds::now(&pub.sec, &pub.nanosec);
  pub.shooter = plan.shooter_route;
  pub.hose = plan.hose_route;
  pub.rollback = plan.rollback_route;
  pub.laid_hose = plan.laid_hose.points;
  pub.hose_start_delay = plan.schedule.hose_start_delay;
  pub.schedule = plan.schedule.samples;
  pub.plan_ms = plan.timing.total_ms;
  pub.shooter_length = plan.shooter_length;
  pub.hose_route_length = plan.hose_route_length;
  pub.rollback_length = plan.rollback_length;
  pub.hose_used = plan.hose_used;
  published_ = std::move(pub);
  // State first: a crash right after publishing must not leave robots with a plan that the
  // restarted coordinator does not know.
  save_state();
  const std::string failed = publish_plan(*published_);
  current_mission_ = id;
  if (!failed.empty()) {
    // The robots may hold part of the plan: say so rather than report it planned.
    publish_status(id, MissionState::kRejected, "writing the plan failed (" + failed + ")",
                   &*published_);
    return;
  }
  publish_status(id, MissionState::kPlanned, "", &*published_);
}

void CoordinatorNode::publish_status(const std::string& id, MissionState state,
                                     const std::string& reason, const PublishedPlan* plan) {
  ffrs_msgs_msg_dds__MissionStatus_ st{};
  dds::now(&st.header.stamp.sec, &st.header.stamp.nanosec);
  st.header.frame_id = const_cast<char*>(cfg_.frame_id.c_str());
  st.mission_id = const_cast<char*>(id.c_str());
  st.state = static_cast<uint8_t>(state);
  st.state_name = const_cast<char*>(coordinator::to_string(state));
  st.reason = const_cast<char*>(reason.c_str());
  if (plan) {
    st.plan_ms = plan->plan_ms;
    st.shooter_length = plan->shooter_length;
    st.hose_length_route = plan->hose_route_length;
    st.rollback_length = plan->rollback_length;
    st.hose_used = plan->hose_used;
  }
  const dds_return_t rc = dds_write(status_w_, &st);
  if (rc < 0) std::fprintf(stderr, "ffrs_coordinator: writing a status: %s\n", dds_strretcode(rc));
  std::fprintf(stderr, "ffrs_coordinator: [%s] %s%s%s\n", id.c_str(), coordinator::to_string(state),
               reason.empty() ? "" : ": ", reason.c_str());
}

}  // namespace ffrs::fleet
