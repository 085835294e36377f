#include "ffrs_fleet/coordinator_node.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

#include "ffrs_core/zones.hpp"
#include "ffrs_dds/convert.hpp"
#include "ffrs_dds/zones_msg.hpp"
#include "ffrs_interfaces/topics.hpp"
#include "ffrs_msgs/msg/Mission.h"
#include "ffrs_msgs/msg/MissionStatus.h"
#include "ffrs_msgs/msg/Schedule.h"
#include "ffrs_msgs/msg/ShootingCandidate.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Path.h"

namespace ffrs::fleet {

using coordinator::MissionPlan;
using coordinator::MissionRequest;
using coordinator::MissionState;

namespace {

/// The fire of a request, as the statuses before the plan carry it (std::nullopt: no fire).
std::optional<PublishedPlan> fire_only(const MissionRequest& rq) {
  if (!rq.fire) return std::nullopt;
  PublishedPlan p;
  p.mission_id = rq.mission_id;
  p.has_fire = true;
  p.fire = *rq.fire;
  return p;
}

/// "(reason): summary" or just the reason.
std::string with_summary(const std::string& reason, const PublishedPlan& plan) {
  return plan.summary.empty() ? reason : reason + ": " + plan.summary;
}

}  // namespace

namespace {

std::vector<coordinator::PairSpec> specs_of(const CoordinatorConfig& cfg) {
  std::vector<coordinator::PairSpec> out;
  for (const PairConfig& p : cfg.pairs) out.push_back(p.spec);
  return out;
}

/// The fleet's record of a published plan (for restoring it).
coordinator::ActiveMission active_of(const PublishedPlan& p) {
  coordinator::ActiveMission m;
  m.mission_id = p.mission_id;
  m.request = p.request;
  m.has_request = p.has_request;
  m.shooter = p.shooter;
  m.hose = p.hose;
  m.rollback = p.rollback;
  m.laid_hose = p.laid_hose;
  m.revision = p.revision;
  m.revision_reason = p.revision_reason;
  m.time_to_water = p.time_to_water;
  return m;
}

std::string fmt1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

}  // namespace

CoordinatorNode::CoordinatorNode(const CoordinatorConfig& cfg)
    : cfg_(cfg),
      participant_(static_cast<dds_domainid_t>(cfg.domain_id), cfg.security),
      fleet_(specs_of(cfg), cfg.mission, cfg.fleet) {
  using dds::ros_topic;
  const std::string& pre = cfg_.topic_prefix;
  const auto& t = cfg_.topics;
  mission_r_ = participant_.reader(&ffrs_msgs_msg_dds__Mission__desc, ros_topic(pre, t.mission),
                                   topics::kMission.profile);
  map_r_ = participant_.reader(&nav_msgs_msg_dds__OccupancyGrid__desc, ros_topic(pre, t.map),
                               topics::reader_qos(topics::qos(topics::kMap.profile)));
  zones_r_ =
      participant_.reader(&ffrs_msgs_msg_dds__HazardZones__desc, ros_topic(pre, t.hazard_zones),
                          topics::reader_qos(topics::qos(topics::kHazardZones.profile)));
  status_w_ = participant_.writer(&ffrs_msgs_msg_dds__MissionStatus__desc,
                                  ros_topic(pre, t.mission_status), topics::kMissionStatus.profile);
  waitset_ = dds::check(dds_create_waitset(participant_.get()), "dds_create_waitset");
  guard_ = dds::check(dds_create_guardcondition(participant_.get()), "dds_create_guardcondition");
  dds::check(dds_waitset_attach(waitset_, guard_, 0), "attach guard");
  std::vector<dds_entity_t> readers = {mission_r_, map_r_, zones_r_};
  for (const PairConfig& pc : cfg_.pairs) {
    PairIo io;
    const auto& pt = pc.topics;
    const dds_topic_descriptor_t* pose_desc =
        cfg_.pose_with_covariance ? &geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc
                                  : &geometry_msgs_msg_dds__PoseStamped__desc;
    io.shooter_pose_r = participant_.reader(pose_desc, ros_topic(pre, pt.shooter_pose),
                                            topics::kShooterPose.profile);
    io.hose_pose_r =
        participant_.reader(pose_desc, ros_topic(pre, pt.hose_pose), topics::kHosePose.profile);
    io.schedule_w = participant_.writer(&ffrs_msgs_msg_dds__Schedule__desc,
                                        ros_topic(pre, pt.schedule), topics::kSchedule.profile);
    io.shooter_plan_w =
        participant_.writer(&nav_msgs_msg_dds__Path__desc, ros_topic(pre, pt.shooter_plan),
                            topics::kShooterPlan.profile);
    io.hose_plan_w = participant_.writer(&nav_msgs_msg_dds__Path__desc,
                                         ros_topic(pre, pt.hose_plan), topics::kHosePlan.profile);
    io.rollback_w =
        participant_.writer(&nav_msgs_msg_dds__Path__desc, ros_topic(pre, pt.rollback_plan),
                            topics::kRollbackPlan.profile);
    io.laid_w = participant_.writer(&nav_msgs_msg_dds__Path__desc, ros_topic(pre, pt.laid_hose),
                                    topics::kLaidHose.profile);
    readers.push_back(io.shooter_pose_r);
    readers.push_back(io.hose_pose_r);
    io_.push_back(io);
  }
  for (dds_entity_t r : readers) {
    const dds_entity_t rc = dds::check(dds_create_readcondition(r, DDS_ANY_STATE), "readcondition");
    dds::check(dds_waitset_attach(waitset_, rc, r), "attach read condition");
  }
  restore_state();
}

CoordinatorNode::~CoordinatorNode() = default;

int CoordinatorNode::pair_of_mission(const std::string& id) const {
  for (std::size_t p = 0; p < io_.size(); ++p)
    if (!io_[p].current_mission.empty() && io_[p].current_mission == id) return static_cast<int>(p);
  return -1;
}

void CoordinatorNode::restore_state() {
  if (cfg_.state_file.empty()) return;
  std::string err;
  if (::access(ledger_file().c_str(), F_OK) == 0) {
    if (auto records = load_mission_ledger(ledger_file(), &err)) {
      for (MissionRecord& r : *records) {
        ledger_order_.push_back(r.id);
        ledger_[r.id] = std::move(r);
      }
    } else {
      std::fprintf(stderr, "ffrs_coordinator: %s; ignored, no mission remembered\n", err.c_str());
    }
  }
  if (::access(cfg_.state_file.c_str(), F_OK) != 0) {
    std::fprintf(stderr, "ffrs_coordinator: no state file '%s' yet: starting without a plan\n",
                 cfg_.state_file.c_str());
  } else if (auto plans = load_state(cfg_.state_file, &err)) {
    for (PublishedPlan& p : *plans) {
      int pair = p.pair_id.empty() ? 0 : fleet_.pair_index(p.pair_id);
      if (pair < 0) {
        std::fprintf(stderr,
                     "ffrs_coordinator: the state file's plan of mission %s is for pair '%s', "
                     "which the configuration has not: not restored\n",
                     p.mission_id.c_str(), p.pair_id.c_str());
        continue;
      }
      PairIo& io = io_[static_cast<std::size_t>(pair)];
      if (io.published && io.published->current) continue;  // one plan per pair
      p.pair_id = cfg_.pairs[static_cast<std::size_t>(pair)].spec.id;
      // The ledger is written before every status: a plan it records as superseded stays so.
      if (auto it = ledger_.find(p.mission_id);
          it != ledger_.end() && (it->second.state == MissionState::kSuperseded ||
                                  it->second.state == MissionState::kRejected))
        p.current = false;
      io.published = std::move(p);
      const PublishedPlan& pub = *io.published;
      // A superseded plan set stays unpublished: no robot may receive it again.
      if (pub.current) {
        const std::string failed = publish_plan(io, pub);
        if (!failed.empty())
          std::fprintf(stderr, "ffrs_coordinator: republishing the restored plan: %s\n",
                       failed.c_str());
        io.current_mission = pub.mission_id;
        fleet_.set_active(static_cast<std::size_t>(pair), active_of(pub));
      }
      publish_status(pub.mission_id,
                     pub.current ? MissionState::kPlanned : MissionState::kSuperseded,
                     with_summary("restored from the state file after a restart", pub), &pub, pair);
    }
  } else {
    std::fprintf(stderr, "ffrs_coordinator: %s; ignored, starting without a plan\n", err.c_str());
  }
  // Missions that were held or being planned when the process stopped get a final status.
  std::vector<std::string> lost;
  for (const std::string& id : ledger_order_) {
    const MissionRecord& r = ledger_[id];
    if (r.state == MissionState::kAccepted || r.state == MissionState::kPlanning)
      lost.push_back(id);
  }
  for (const std::string& id : lost)
    publish_status(
        id, MissionState::kRejected,
        std::string("lost: the coordinator stopped while the mission was ") +
            (ledger_[id].state == MissionState::kPlanning ? "being planned" : "waiting") +
            "; nothing of it was published, send it again");
}

void CoordinatorNode::remember(const std::string& id, MissionState state,
                               const std::string& reason) {
  auto it = ledger_.find(id);
  if (it == ledger_.end()) {
    it = ledger_.emplace(id, MissionRecord{id, state, false, reason}).first;
    ledger_order_.push_back(id);
    // The oldest records go; a pair's current mission is kept (moved to the end), so that it
    // stays in the ledger that is saved.
    for (std::size_t turns = ledger_order_.size();
         ledger_order_.size() > static_cast<std::size_t>(cfg_.mission_retention) && turns > 0;
         --turns) {
      std::string oldest = std::move(ledger_order_.front());
      ledger_order_.pop_front();
      if (pair_of_mission(oldest) < 0)
        ledger_.erase(oldest);
      else
        ledger_order_.push_back(std::move(oldest));
    }
  }
  it->second.state = state;
  it->second.reason = reason;
  it->second.planned = it->second.planned || state == MissionState::kPlanned;
  if (cfg_.state_file.empty()) return;
  std::vector<MissionRecord> records;
  records.reserve(ledger_order_.size());
  for (const std::string& k : ledger_order_) {
    auto r = ledger_.find(k);
    if (r != ledger_.end()) records.push_back(r->second);
  }
  std::string err;
  if (!save_mission_ledger(ledger_file(), records, &err))
    std::fprintf(stderr, "ffrs_coordinator: mission ledger not saved: %s\n", err.c_str());
}

void CoordinatorNode::save_state() {
  if (cfg_.state_file.empty()) return;
  std::vector<PublishedPlan> plans;
  for (const PairIo& io : io_)
    if (io.published) plans.push_back(*io.published);
  if (plans.empty()) return;
  std::string err;
  if (!fleet::save_state(cfg_.state_file, plans, &err))
    std::fprintf(stderr, "ffrs_coordinator: state not saved: %s\n", err.c_str());
}

std::string CoordinatorNode::publish_plan(const PairIo& io, const PublishedPlan& p) {
  std::string failed;  // the first write that failed, with DDS's reason
  auto write_path = [&](dds_entity_t w, const Path& path, const char* what) {
    std::vector<geometry_msgs_msg_dds__PoseStamped_> storage;
    nav_msgs_msg_dds__Path_ msg;
    dds::path_to_msg(path, cfg_.frame_id.c_str(), p.sec, p.nanosec, &storage, &msg);
    const dds_return_t rc = dds_write(w, &msg);
    if (rc < 0 && failed.empty()) failed = std::string(what) + ": " + dds_strretcode(rc);
  };
  write_path(io.shooter_plan_w, p.shooter, "shooter route");
  write_path(io.hose_plan_w, p.hose, "hose robot route");
  write_path(io.rollback_w, p.rollback, "rollback");
  write_path(io.laid_w, p.laid_hose, "laid hose");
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
  sch.pair_id = const_cast<char*>(p.pair_id.c_str());
  sch.revision = p.revision;
  const dds_return_t rc = dds_write(io.schedule_w, &sch);
  if (rc < 0 && failed.empty()) failed = std::string("schedule: ") + dds_strretcode(rc);
  return failed;
}

int CoordinatorNode::run() {
  std::fprintf(stderr, "ffrs_coordinator: domain %d, missions on rt/%s%s, %zu pair%s\n",
               cfg_.domain_id, cfg_.topic_prefix.c_str(), cfg_.topics.mission.c_str(), io_.size(),
               io_.size() == 1 ? "" : "s");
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

bool CoordinatorNode::ready() const {
  if (waiting_for().empty()) return true;
  // Several pairs: a silent robot (a pair out of service) does not hold every mission once
  // discovery has had map_wait since the start; its pair is then not assigned ("no pose").
  return io_.size() > 1 && fleet_.has_map() &&
         std::chrono::steady_clock::now() - started_ >
             std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                 std::chrono::duration<double>(cfg_.map_wait));
}

std::string CoordinatorNode::waiting_for() const {
  if (!fleet_.has_map()) return "the map";
  for (std::size_t p = 0; p < io_.size(); ++p) {
    const bool s = fleet_.track(p, true).pose.has_value();
    const bool h = fleet_.track(p, false).pose.has_value();
    if (s && h) continue;
    if (io_.size() == 1) return !s ? "the shooter's pose" : "the hose robot's pose";
    return "the pose of " + (!s ? cfg_.pairs[p].spec.shooter_id : cfg_.pairs[p].spec.hose_id);
  }
  return "";
}

void CoordinatorNode::take_inputs() {
  std::string world_change;  // why every active mission is re-checked
  dds::take_each<nav_msgs_msg_dds__OccupancyGrid_>(map_r_, [&](const auto& m) {
    std::string err;
    auto grid = dds::grid_from_msg(m, cfg_.map_limits, &err);
    if (!grid) {
      std::fprintf(stderr, "ffrs_coordinator: map rejected: %s\n", err.c_str());
      return;
    }
    fleet_.set_map(std::make_shared<const MapContext>(std::move(*grid)));
    if (!fleet_.zones().empty() && !fleet_.set_zones(fleet_.zones(), &err))
      std::fprintf(stderr, "ffrs_coordinator: missions on this map are refused: zones: %s\n",
                   err.c_str());
    world_change = "map update";
  });
  dds::take_each<ffrs_msgs_msg_dds__HazardZones_>(zones_r_, [&](const auto& m) {
    if (take_zones(m) && world_change.empty()) world_change = "hazard zones changed";
  });
  std::vector<std::pair<std::size_t, std::string>> left;  // robots that left their routes
  for (std::size_t p = 0; p < io_.size(); ++p) {
    for (const bool shooter : {true, false}) {
      const char* who = shooter ? "shooter" : "hose";
      const std::string& rid = shooter ? cfg_.pairs[p].spec.shooter_id : cfg_.pairs[p].spec.hose_id;
      auto take = [&](const geometry_msgs_msg_dds__Pose_& pose, const char* frame) {
        std::string err;
        auto q = dds::pose_from_msg(pose, &err);
        if (!q || !dds::frame_matches(frame, cfg_.frame_id)) {
          std::fprintf(stderr, "ffrs_coordinator: %s pose rejected: %s\n",
                       io_.size() == 1 ? who : rid.c_str(), q ? "unknown frame" : err.c_str());
          return;
        }
        if (fleet_.set_pose(p, shooter, *q))
          left.emplace_back(p, "robot " + rid + " left its route (" +
                                   fmt1(fleet_.track(p, shooter).progress.deviation) +
                                   " m from it)");
      };
      const dds_entity_t reader = shooter ? io_[p].shooter_pose_r : io_[p].hose_pose_r;
      if (cfg_.pose_with_covariance)
        dds::take_each<geometry_msgs_msg_dds__PoseWithCovarianceStamped_>(
            reader, [&](const auto& m) { take(m.pose.pose, m.header.frame_id); });
      else
        dds::take_each<geometry_msgs_msg_dds__PoseStamped_>(
            reader, [&](const auto& m) { take(m.pose, m.header.frame_id); });
    }
  }
  // Missions. Each is validated while its strings are on loan.
  std::vector<MissionIntake> missions;
  dds::take_each<ffrs_msgs_msg_dds__Mission_>(mission_r_, [&](const auto& m) {
    missions.push_back(mission_request_from_msg(m, cfg_.frame_id));
  });
  auto planned_before = [&](const std::string& id) {
    const auto known = ledger_.find(id);
    return known != ledger_.end() && known->second.planned;
  };
  auto hold = [&](MissionIntake m) {
    for (HeldMission& h : held_)
      if (h.mission.id == m.id) {  // a copy: held since the first
        h.mission = std::move(m);
        return;
      }
    char why[200];
    std::snprintf(why, sizeof why, "held for up to %.1f s: waiting for %s", cfg_.map_wait,
                  waiting_for().c_str());
    const auto fire = m.request ? fire_only(*m.request) : std::nullopt;
    publish_status(m.status_id, MissionState::kAccepted, why, fire ? &*fire : nullptr);
    held_.push_back({std::move(m), std::chrono::steady_clock::now()});
  };
  if (io_.size() == 1) {
    // One pair: only the newest mission is planned; every older one is superseded.
    const std::string newest = missions.empty() ? std::string() : missions.back().id;
    // A copy of the same mission (a client writing it again) supersedes nothing.
    if (!held_.empty() && !missions.empty() && held_.front().mission.id != newest) {
      publish_status(held_.front().mission.status_id, MissionState::kSuperseded,
                     "superseded by a newer mission");
      held_.clear();
    }
    for (std::size_t k = 0; k + 1 < missions.size(); ++k)
      if (missions[k].id != newest)
        publish_status(missions[k].status_id, MissionState::kSuperseded,
                       "superseded by a newer mission");
    if (!missions.empty()) {
      MissionIntake m = std::move(missions.back());
      missions.clear();
      if (m.request && !ready() && cfg_.map_wait > 0 && !planned_before(m.id))
        hold(std::move(m));
      else
        missions.push_back(std::move(m));
    }
  } else {
    std::vector<MissionIntake> now;
    for (MissionIntake& m : missions) {
      if (m.request && !ready() && cfg_.map_wait > 0 && !planned_before(m.id))
        hold(std::move(m));
      else
        now.push_back(std::move(m));
    }
    missions = std::move(now);
  }
  if (!held_.empty() && (ready() || held_wait() == 0)) {
    for (HeldMission& h : held_) missions.push_back(std::move(h.mission));
    held_.clear();
  }
  if (!missions.empty()) handle_missions(std::move(missions));
  // The world changed or a robot left its route: re-check, replan what is invalidated.
  if (!world_change.empty()) apply_replans(fleet_.recheck(world_change));
  for (const auto& [p, why] : left)
    if (fleet_.has_map() && fleet_.active(p)) apply_replans({fleet_.replan(p, why)});
  publish_progress();
}

dds_duration_t CoordinatorNode::held_wait() const {
  if (held_.empty()) return DDS_INFINITY;
  auto first = held_.front().received;
  for (const HeldMission& h : held_) first = std::min(first, h.received);
  const auto end = first + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(cfg_.map_wait));
  const auto left = end - std::chrono::steady_clock::now();
  if (left <= std::chrono::steady_clock::duration::zero()) return 0;
  return std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
}

bool CoordinatorNode::newer_mission_waiting() {
  return dds::any_unread<ffrs_msgs_msg_dds__Mission_>(mission_r_, [](const auto&) { return true; });
}

void CoordinatorNode::supersede(std::size_t pair, const std::string& reason) {
  PairIo& io = io_[pair];
  if (io.current_mission.empty()) return;
  // State first: a crash right after the status must not bring the superseded plan back.
  if (io.published && io.published->mission_id == io.current_mission) {
    io.published->current = false;
    save_state();
  }
  const std::string id = io.current_mission;
  io.current_mission.clear();
  fleet_.clear_active(pair);
  publish_status(id, MissionState::kSuperseded, reason, nullptr, static_cast<int>(pair));
}

void CoordinatorNode::handle_missions(std::vector<MissionIntake> missions) {
  const bool single = io_.size() == 1;
  char within[48];
  std::snprintf(within, sizeof within, " (waited %.1f s)", cfg_.map_wait);
  std::vector<std::pair<std::size_t, MissionIntake>> named;  // (pair, mission)
  std::vector<MissionIntake> unnamed;
  std::vector<std::string> seen;
  for (MissionIntake& m : missions) {
    const std::string& id = m.id;
    if (std::find(seen.begin(), seen.end(), id) != seen.end()) continue;  // a copy
    seen.push_back(id);
    if (m.id != m.status_id) {  // the id itself is invalid
      publish_status(m.status_id, MissionState::kRejected, m.reason);
      continue;
    }
    if (const int p = pair_of_mission(id); p >= 0) {
      // Planned before (possibly by this coordinator before a restart): the published plan
      // stands; planning again could publish a different, conflicting plan under the same id.
      const PairIo& io = io_[static_cast<std::size_t>(p)];
      publish_status(
          id, MissionState::kPlanned,
          with_summary("already planned: the published plan of this mission stands", *io.published),
          &*io.published, p);
      continue;
    }
    if (auto it = ledger_.find(id); it != ledger_.end() && it->second.planned) {
      // Planned before and superseded since: a mission id is planned once (its routes were
      // published and may be in the robots' hands); a new plan needs a new id.
      publish_status(id, MissionState::kSuperseded,
                     "already planned and superseded since: a mission id is planned once, send "
                     "it under a new id");
      continue;
    }
    if (single) supersede(0, "superseded by mission " + id);
    if (!m.request) {  // accepted only once valid
      publish_status(id, MissionState::kRejected, m.reason);
      continue;
    }
    if (!m.pair_id.empty()) {
      const int p = fleet_.pair_index(m.pair_id);
      if (p < 0) {
        std::string list;
        for (const PairConfig& pc : cfg_.pairs) list += (list.empty() ? "" : ", ") + pc.spec.id;
        publish_status(
            id, MissionState::kRejected,
            "invalid request: unknown pair '" + m.pair_id + "' (the pairs: " + list + ")");
        continue;
      }
      named.emplace_back(static_cast<std::size_t>(p), std::move(m));
    } else if (single) {
      named.emplace_back(0, std::move(m));
    } else {
      unnamed.push_back(std::move(m));
    }
  }
  // Two missions of one batch for the same pair: the later one.
  for (std::size_t k = 0; k < named.size(); ++k)
    for (std::size_t j = k + 1; j < named.size(); ++j)
      if (named[j].first == named[k].first) {
        publish_status(named[k].second.id, MissionState::kSuperseded,
                       "superseded by mission " + named[j].second.id + " for the same pair");
        named.erase(named.begin() + static_cast<std::ptrdiff_t>(k));
        --k;
        break;
      }
  auto fire_of = [](const MissionIntake& m) { return fire_only(*m.request); };
  auto all = [&](auto f) {
    for (auto& [p, m] : named) f(m, static_cast<int>(p));
    for (auto& m : unnamed) f(m, -1);
  };
  all([&](MissionIntake& m, int p) {
    if (p >= 0) supersede(static_cast<std::size_t>(p), "superseded by mission " + m.id);
    const auto fire = fire_of(m);
    publish_status(m.id, MissionState::kAccepted, "", fire ? &*fire : nullptr, p);
  });
  if (!fleet_.has_map()) {
    all([&](MissionIntake& m, int) {
      const auto fire = fire_of(m);
      publish_status(
          m.id, MissionState::kRejected,
          "no map received yet on " + dds::ros_topic(cfg_.topic_prefix, cfg_.topics.map) + within,
          fire ? &*fire : nullptr);
    });
    return;
  }
  bool planned_any = false;
  auto finish = [&](const MissionIntake& m, const coordinator::FleetPlanner::Assignment& a,
                    std::size_t k, bool prefer_plan_reason) {
    const MissionPlan& plan = a.plans[k];
    if (a.pair_of[k] >= 0) {
      const std::size_t p = static_cast<std::size_t>(a.pair_of[k]);
      PublishedPlan pub = published_plan_of(plan);
      dds::now(&pub.sec, &pub.nanosec);
      const coordinator::ActiveMission& am = *fleet_.active(p);
      pub.pair_id = cfg_.pairs[p].spec.id;
      pub.revision = am.revision;
      pub.revision_reason = am.revision_reason;
      pub.has_request = true;
      pub.request = am.request;
      io_[p].published = std::move(pub);
      io_[p].current_mission = m.id;
      // State first: a crash right after publishing must not leave robots with a plan that
      // the restarted coordinator does not know.
      save_state();
      const std::string failed = publish_plan(io_[p], *io_[p].published);
      if (!failed.empty()) {
        // The robots may hold part of the plan: say so rather than report it planned.
        publish_status(m.id, MissionState::kRejected, "writing the plan failed (" + failed + ")",
                       &*io_[p].published, static_cast<int>(p));
        return;
      }
      planned_any = true;
      const std::string& summary = io_[p].published->summary;
      publish_status(m.id, MissionState::kPlanned,
                     single ? summary
                            : "pair " + cfg_.pairs[p].spec.id + " assigned" +
                                  (summary.empty() ? "" : ": " + summary),
                     &*io_[p].published, static_cast<int>(p));
      return;
    }
    PublishedPlan figures = published_plan_of(plan);  // the status carries the figures
    if (m.request->fire && !figures.has_fire) {       // rejected before the fire's report was made
      figures.has_fire = true;
      figures.fire = *m.request->fire;
    }
    const bool cancelled = plan.rejection == coordinator::Rejection::kCancelled;
    std::string reason = prefer_plan_reason && !plan.reason.empty() ? plan.reason : a.why[k];
    if (reason.empty()) reason = plan.reason;
    publish_status(m.id, cancelled ? MissionState::kSuperseded : MissionState::kRejected,
                   cancelled ? "cancelled: superseded by a newer mission" : reason, &figures);
  };
  const CancelFn cancel = [this, single] { return single && newer_mission_waiting(); };
  for (auto& [p, m] : named) {
    const auto fire = fire_of(m);
    if (!fleet_.track(p, true).pose || !fleet_.track(p, false).pose) {
      const bool s = !fleet_.track(p, true).pose;
      publish_status(m.id, MissionState::kRejected,
                     single ? std::string("no pose received yet for the ") +
                                  (s ? "water-shooting robot" : "hose-extension robot") + within
                            : "no pose received yet for " +
                                  (s ? cfg_.pairs[p].spec.shooter_id : cfg_.pairs[p].spec.hose_id) +
                                  " of pair " + cfg_.pairs[p].spec.id + within,
                     fire ? &*fire : nullptr);
      continue;
    }
    publish_status(m.id, MissionState::kPlanning, "", fire ? &*fire : nullptr, static_cast<int>(p));
    const auto a = fleet_.assign({*m.request}, {p}, cancel);
    finish(m, a, 0, true);
  }
  if (!unnamed.empty()) {
    std::vector<std::size_t> free;
    std::string busy;
    for (std::size_t p = 0; p < io_.size(); ++p) {
      if (io_[p].current_mission.empty())
        free.push_back(p);
      else
        busy += (busy.empty() ? "" : ", ") + cfg_.pairs[p].spec.id + " (mission " +
                io_[p].current_mission + ")";
    }
    if (free.empty()) {
      for (const MissionIntake& m : unnamed) {
        const auto fire = fire_of(m);
        publish_status(m.id, MissionState::kRejected,
                       "no free pair: every pair has an active mission (" + busy +
                           "); name a pair to supersede its mission",
                       fire ? &*fire : nullptr);
      }
    } else {
      // Every mission of a joint assignment is planned for every free pair: a burst is cut to
      // the first kMaxJoint missions (at most one pair each anyway), the rest answered at once.
      constexpr std::size_t kMaxJoint = 8;
      const std::size_t keep = kMaxJoint;
      for (std::size_t k = keep; k < unnamed.size(); ++k) {
        const auto fire = fire_of(unnamed[k]);
        publish_status(unnamed[k].id, MissionState::kRejected,
                       "no free pair left: more than " + std::to_string(keep) +
                           " missions without a pair arrived at once for " +
                           std::to_string(free.size()) + " free pairs; send it again later",
                       fire ? &*fire : nullptr);
      }
      if (unnamed.size() > keep) unnamed.resize(keep);
      std::vector<MissionRequest> rqs;
      for (const MissionIntake& m : unnamed) {
        const auto fire = fire_of(m);
        publish_status(m.id, MissionState::kPlanning, "", fire ? &*fire : nullptr);
        rqs.push_back(*m.request);
      }
      const auto a = fleet_.assign(rqs, free);
      for (std::size_t k = 0; k < unnamed.size(); ++k) finish(unnamed[k], a, k, false);
    }
  }
  // A new hose may cross the remaining routes of the other pairs.
  if (planned_any && io_.size() > 1) apply_replans(fleet_.recheck("another pair's new plan"));
}

void CoordinatorNode::apply_replans(const std::vector<coordinator::FleetPlanner::Replan>& rs) {
  for (const auto& r : rs) {
    const std::size_t p = r.pair;
    PairIo& io = io_[p];
    if (r.unchanged) {
      std::fprintf(stderr,
                   "ffrs_coordinator: [%s] re-checked (%s): the replan gives the same routes, "
                   "nothing republished\n",
                   r.mission_id.c_str(), r.reason.c_str());
      continue;
    }
    if (!r.replanned) {
      const std::uint32_t rev = io.published ? io.published->revision : 0;
      const std::string reason = "no replan: revision " + std::to_string(rev) + " is invalid (" +
                                 r.reason + ") and planning it again failed: " + r.plan.reason;
      if (io.published) {
        io.published->current = false;
        save_state();
      }
      io.current_mission.clear();
      fleet_.clear_active(p, /*keep_obstacles=*/true);  // its hose and shooter are out there
      publish_status(r.mission_id, MissionState::kRejected, reason,
                     io.published ? &*io.published : nullptr, static_cast<int>(p));
      continue;
    }
    const coordinator::ActiveMission& am = *fleet_.active(p);
    PublishedPlan pub = published_plan_of(r.plan);
    dds::now(&pub.sec, &pub.nanosec);
    pub.pair_id = cfg_.pairs[p].spec.id;
    pub.revision = am.revision;
    pub.revision_reason = am.revision_reason;
    pub.has_request = true;
    pub.request = am.request;
    io.published = std::move(pub);
    save_state();
    const std::string failed = publish_plan(io, *io.published);
    if (!failed.empty()) {
      publish_status(r.mission_id, MissionState::kRejected,
                     "writing the replan failed (" + failed + ")", &*io.published,
                     static_cast<int>(p));
      continue;
    }
    publish_status(r.mission_id, MissionState::kPlanned,
                   "replanned, revision " + std::to_string(am.revision) + ": " + r.reason,
                   &*io.published, static_cast<int>(p));
  }
}

void CoordinatorNode::publish_progress() {
  const auto now = std::chrono::steady_clock::now();
  for (std::size_t p = 0; p < io_.size(); ++p) {
    PairIo& io = io_[p];
    if (io.current_mission.empty() || !io.published) continue;
    const auto& ts = fleet_.track(p, true);
    const auto& th = fleet_.track(p, false);
    const double dev = std::max(ts.progress.deviation, th.progress.deviation);
    if (std::abs(ts.progress.s - io.shown_s_shooter) < 0.5 &&
        std::abs(th.progress.s - io.shown_s_hose) < 0.5 && std::abs(dev - io.shown_dev) < 0.5)
      continue;
    if (std::chrono::duration<double>(now - io.last_progress).count() < cfg_.progress_period)
      continue;
    io.last_progress = now;
    io.shown_s_shooter = ts.progress.s;
    io.shown_s_hose = th.progress.s;
    io.shown_dev = dev;
    publish_status(io.current_mission, MissionState::kPlanned,
                   "under way: shooter " + fmt1(ts.progress.s) + " of " + fmt1(ts.progress.length) +
                       " m, hose robot " + fmt1(th.progress.s) + " of " + fmt1(th.progress.length) +
                       " m" + (th.on_rollback ? " (rollback)" : ""),
                   &*io.published, static_cast<int>(p), /*remember=*/false);
  }
}

void CoordinatorNode::publish_status(const std::string& id, MissionState state,
                                     const std::string& reason, const PublishedPlan* plan, int pair,
                                     bool remember_it) {
  // Before the status: a crash after it must not lose the state.
  if (remember_it) remember(id, state, reason);
  ffrs_msgs_msg_dds__MissionStatus_ st{};
  dds::now(&st.header.stamp.sec, &st.header.stamp.nanosec);
  st.header.frame_id = const_cast<char*>(cfg_.frame_id.c_str());
  st.mission_id = const_cast<char*>(id.c_str());
  st.state = static_cast<uint8_t>(state);
  st.state_name = const_cast<char*>(coordinator::to_string(state));
  st.reason = const_cast<char*>(reason.c_str());
  st.shooting_pose.orientation.w = 1.0;  // a valid rotation also when there is no pose
  std::string empty;
  st.pair_id = const_cast<char*>(empty.c_str());
  st.revision_reason = const_cast<char*>(empty.c_str());
  if (pair >= 0) {
    const std::size_t p = static_cast<std::size_t>(pair);
    st.pair_id = const_cast<char*>(cfg_.pairs[p].spec.id.c_str());
    const auto& ts = fleet_.track(p, true);
    const auto& th = fleet_.track(p, false);
    if (fleet_.active(p) && fleet_.active(p)->mission_id == id) {
      st.shooter_progress = ts.progress.s;
      st.shooter_deviation = ts.progress.deviation;
      st.hose_progress = th.progress.s;
      st.hose_deviation = th.progress.deviation;
      st.hose_on_rollback = th.on_rollback;
    }
  }
  std::vector<ffrs_msgs_msg_dds__ShootingCandidate_> candidates;
  if (plan) {
    st.plan_ms = plan->plan_ms;
    st.shooter_length = plan->shooter_length;
    st.hose_length_route = plan->hose_route_length;
    st.rollback_length = plan->rollback_length;
    st.hose_used = plan->hose_used;
    st.time_to_water = plan->time_to_water;
    if (!plan->pair_id.empty()) {
      st.revision = plan->revision;
      st.revision_reason = const_cast<char*>(plan->revision_reason.c_str());
    }
    if (plan->has_shooting_pose) {
      st.has_shooting_pose = true;
      st.shooting_pose = dds::pose_to_msg(plan->shooting_pose);
    }
    if (plan->has_fire) {
      st.has_fire = true;
      st.fire.position.x = plan->fire.center.x;
      st.fire.position.y = plan->fire.center.y;
      st.fire.radius = plan->fire.radius;
      st.fire.heat_release_rate = plan->fire.heat_release_rate;
      st.fire.wind_direction = plan->fire.wind_direction;
      st.fire.wind_speed = plan->fire.wind_speed;
      st.robot_zone_radius = plan->robot_zone_radius;
      st.hose_zone_radius = plan->hose_zone_radius;
    }
    // The candidates on the final status only (planned, rejected, superseded).
    if (state != MissionState::kAccepted && state != MissionState::kPlanning) {
      candidates.reserve(plan->candidates.size());
      for (const PublishedCandidate& c : plan->candidates)
        candidates.push_back({c.pose.x, c.pose.y, c.pose.yaw, c.verdict});
      st.candidates._buffer = candidates.data();
      st.candidates._length = st.candidates._maximum = static_cast<uint32_t>(candidates.size());
      st.candidates._release = false;
    }
  }
  const dds_return_t rc = dds_write(status_w_, &st);
  if (rc < 0) std::fprintf(stderr, "ffrs_coordinator: writing a status: %s\n", dds_strretcode(rc));
  std::fprintf(stderr, "ffrs_coordinator: [%s] %s%s%s\n", id.c_str(), coordinator::to_string(state),
               reason.empty() ? "" : ": ", reason.c_str());
}

bool CoordinatorNode::take_zones(const ffrs_msgs_msg_dds__HazardZones_& msg) {
  std::string err;
  auto zones = dds::zones_from_msg(msg, cfg_.frame_id, &err);
  const std::size_t n_old = fleet_.zones().size();
  const std::string kept =
      "the previous " + std::to_string(n_old) + (n_old == 1 ? " zone is" : " zones are") + " kept";
  if (!zones) {
    std::fprintf(stderr, "ffrs_coordinator: %s; %s\n", err.c_str(), kept.c_str());
    return false;
  }
  if (!fleet_.set_zones(*zones, &err)) {
    std::fprintf(stderr, "ffrs_coordinator: hazard zones refused: %s; %s\n", err.c_str(),
                 kept.c_str());
    return false;
  }
  std::string list;
  for (const Zone& z : fleet_.zones()) {
    char one[160];
    if (z.kind == Zone::Kind::kCircle)
      std::snprintf(one, sizeof one, "%s'%s' circle (%.1f, %.1f) r %.1f m",
                    list.empty() ? "" : ", ", dds::clip_text(z.id.c_str()).c_str(), z.center.x,
                    z.center.y, z.radius);
    else
      std::snprintf(one, sizeof one, "%s'%s' polygon of %zu vertices", list.empty() ? "" : ", ",
                    dds::clip_text(z.id.c_str()).c_str(), z.polygon.size());
    list += one;
  }
  const std::size_t n = fleet_.zones().size();
  std::fprintf(stderr, "ffrs_coordinator: hazard zones: %zu zone%s%s%s; %s\n", n, n == 1 ? "" : "s",
               n == 0 ? "" : ": ", list.c_str(),
               fleet_.has_map() ? "the next mission is planned with them, active ones re-checked"
                                : "used once the map is in");
  // Say which current plans enter a zone (they are re-checked and replanned next).
  for (std::size_t p = 0; p < io_.size(); ++p) {
    const auto& pub = io_[p].published;
    if (!pub || !pub->current || io_[p].current_mission.empty()) continue;
    for (const Zone& z : fleet_.zones()) {
      for (const auto& [name, path] :
           {std::pair<const char*, const Path*>{"shooter route", &pub->shooter},
            {"hose robot route", &pub->hose},
            {"rollback", &pub->rollback},
            {"laid hose", &pub->laid_hose}}) {
        const bool enters = std::any_of(path->begin(), path->end(), [&](const Pose2D& q) {
          return zone_contains(z, {q.x, q.y});
        });
        if (enters) {
          std::fprintf(stderr,
                       "ffrs_coordinator: warning: the %s of the current mission %s enters hazard "
                       "zone '%s': re-checking it\n",
                       name, pub->mission_id.c_str(), dds::clip_text(z.id.c_str()).c_str());
          break;
        }
      }
    }
  }
  return true;
}

}  // namespace ffrs::fleet
