// The planner process against bad input on every topic, pre-emption, and a good request after
// each failure. The test talks to a real ffrs_planner process over DDS (loopback config from
// CYCLONEDDS_URI, its own domain id and topic prefix).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "ffrs_core/collision_checker.hpp"
#include "ffrs_dds/convert.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_msgs/msg/PlanRequest.h"
#include "ffrs_msgs/msg/PlanStatus.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Path.h"

extern char** environ;

namespace {

using ffrs::dds::Profile;
using ffrs::dds::ros_topic;

int domain() {
  const char* d = std::getenv("FFRS_TEST_DOMAIN");
  return d ? std::atoi(d) : 41;
}

struct Status {
  std::string id, name, reason;
  int code = -1;
  double length = 0;
  unsigned points = 0;
  long seq = -1;  // arrival order (one writer: the planner's order)
};

class PlannerProcess : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    prefix_ = "input" + std::to_string(getpid()) + "/";
    const std::string dom = std::to_string(domain());
    std::vector<std::string> args = {
        FFRS_PLANNER_EXE, "--config", std::string(FFRS_REPO_DIR) + "/config/planner.yaml",
        "--domain",       dom,        "--prefix",
        prefix_};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ASSERT_EQ(posix_spawn(&pid_, FFRS_PLANNER_EXE, nullptr, nullptr, argv.data(), environ), 0);
    p_ = new ffrs::dds::Participant(domain());
    status_ = p_->reader(&ffrs_msgs_msg_dds__PlanStatus__desc,
                         ros_topic(prefix_, "ffrs/plan_status"), Profile::kStatus);
    path_ = p_->reader(&nav_msgs_msg_dds__Path__desc, ros_topic(prefix_, "plan"), Profile::kPlan);
    map_w_ = p_->writer(&nav_msgs_msg_dds__OccupancyGrid__desc, ros_topic(prefix_, "map"),
                        Profile::kMap);
    req_w_ = p_->writer(&ffrs_msgs_msg_dds__PlanRequest__desc,
                        ros_topic(prefix_, "ffrs/plan_request"), Profile::kCommand);
    goal_w_ = p_->writer(&geometry_msgs_msg_dds__PoseStamped__desc, ros_topic(prefix_, "goal_pose"),
                         Profile::kGoal);
    pose_w_ = p_->writer(&geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc,
                         ros_topic(prefix_, "initialpose"), Profile::kPose);
    ASSERT_TRUE(ffrs::dds::wait_for_writers(status_, 1, 20.0)) << "planner did not come up";
    ASSERT_TRUE(ffrs::dds::wait_for_readers(req_w_, 1, 20.0));
    ASSERT_TRUE(ffrs::dds::wait_for_readers(map_w_, 1, 20.0));
    ASSERT_TRUE(ffrs::dds::wait_for_readers(goal_w_, 1, 20.0));
    ASSERT_TRUE(ffrs::dds::wait_for_readers(pose_w_, 1, 20.0));
  }
  static void TearDownTestSuite() {
    delete p_;
    p_ = nullptr;
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int st = 0;
      waitpid(pid_, &st, 0);
      exit_status_ = st;
    }
  }

  // Collects statuses until one with `id` arrives (or the timeout).
  static Status wait_status(const std::string& id, double timeout_s = 20.0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      void* s[16] = {nullptr};
      dds_sample_info_t in[16];
      const dds_return_t n = dds_take(status_, s, in, 16, 16);
      for (int i = 0; i < n; ++i) {
        if (!in[i].valid_data) continue;
        const auto* m = static_cast<const ffrs_msgs_msg_dds__PlanStatus_*>(s[i]);
        Status st{m->request_id, m->status_name, m->reason,  m->status,
                  m->length,     m->points,      ++arrivals_};
        seen_[st.id].push_back(st);
      }
      if (n > 0) dds_return_loan(status_, s, n);
      auto it = seen_.find(id);
      if (it != seen_.end() && !it->second.empty()) {
        Status st = it->second.front();
        it->second.erase(it->second.begin());
        return st;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return Status{id, "timeout", "", -1};
  }

  static geometry_msgs_msg_dds__PoseStamped_ stamped(double x, double y, double yaw,
                                                     const char* frame = "map") {
    geometry_msgs_msg_dds__PoseStamped_ m{};
    m.header.frame_id = const_cast<char*>(frame);
    m.pose = ffrs::dds::pose_to_msg({x, y, yaw});
    return m;
  }

  static Status request(const std::string& id, const geometry_msgs_msg_dds__PoseStamped_& start,
                        const geometry_msgs_msg_dds__PoseStamped_& goal, bool has_start = true) {
    ffrs_msgs_msg_dds__PlanRequest_ r{};
    r.request_id = const_cast<char*>(id.c_str());
    r.robot_id = const_cast<char*>("");
    r.smoother = const_cast<char*>("");
    r.has_start = has_start;
    r.start = start;
    r.goal = goal;
    EXPECT_GE(dds_write(req_w_, &r), 0);
    return wait_status(id);
  }

  static void send_map(uint32_t w, uint32_t h, float res, std::vector<std::int8_t> data,
                       const char* frame = "map") {
    nav_msgs_msg_dds__OccupancyGrid_ m{};
    m.header.frame_id = const_cast<char*>(frame);
    m.info.width = w;
    m.info.height = h;
    m.info.resolution = res;
    m.info.origin.orientation.w = 1.0;
    m.data._buffer = data.data();
    m.data._length = m.data._maximum = static_cast<uint32_t>(data.size());
    ASSERT_GE(dds_write(map_w_, &m), 0);
  }

  // A 100 x 60 m map with a block in the middle.
  static std::vector<std::int8_t> plant() {
    std::vector<std::int8_t> d(100 * 60, 0);
    for (int j = 20; j < 40; ++j)
      for (int i = 40; i < 60; ++i) d[j * 100 + i] = 100;
    return d;
  }

  static inline pid_t pid_ = 0;
  static inline int exit_status_ = -1;
  static inline std::string prefix_;
  static inline ffrs::dds::Participant* p_ = nullptr;
  static inline dds_entity_t status_, path_, map_w_, req_w_, goal_w_, pose_w_;
  static inline std::map<std::string, std::vector<Status>> seen_;
  static inline long arrivals_ = 0;
};

TEST_F(PlannerProcess, BadInputGetsAStatusAndTheNextGoodRequestSucceeds) {
  const auto s0 = stamped(10, 10, 0), g0 = stamped(90, 50, 0);
  // No map yet.
  EXPECT_EQ(request("r-nomap", s0, g0).name, "no_map");

  // Malformed maps: each rejected with its reason, the component keeps serving.
  send_map(10, 10, 1.0f, std::vector<std::int8_t>(99, 0));
  Status st = wait_status("map");
  EXPECT_EQ(st.name, "bad_map");
  EXPECT_NE(st.reason.find("width x height"), std::string::npos) << st.reason;
  send_map(10, 10, std::nanf(""), std::vector<std::int8_t>(100, 0));
  st = wait_status("map");
  EXPECT_EQ(st.name, "bad_map");
  EXPECT_NE(st.reason.find("resolution"), std::string::npos) << st.reason;
  send_map(10, 10, -1.0f, std::vector<std::int8_t>(100, 0));
  EXPECT_EQ(wait_status("map").name, "bad_map");
  send_map(100000, 100000, 1.0f, std::vector<std::int8_t>(16, 0));  // memory bomb
  st = wait_status("map");
  EXPECT_EQ(st.name, "bad_map");
  EXPECT_NE(st.reason.find("exceeds"), std::string::npos) << st.reason;
  send_map(100, 60, 1.0f, plant(), "odom");
  st = wait_status("map");
  EXPECT_EQ(st.name, "bad_map");
  EXPECT_NE(st.reason.find("frame"), std::string::npos) << st.reason;
  EXPECT_EQ(request("r-still-nomap", s0, g0).name, "no_map");

  send_map(100, 60, 1.0f, plant());
  EXPECT_EQ(wait_status("map").name, "accepted");

  // Bad poses.
  auto nan_goal = stamped(90, 50, 0);
  nan_goal.pose.position.x = std::nan("");
  st = request("r-nan", s0, nan_goal);
  EXPECT_EQ(st.name, "invalid_input");
  auto unnormalised = stamped(90, 50, 0);
  unnormalised.pose.orientation.w = 3.0;
  st = request("r-quat", s0, unnormalised);
  EXPECT_EQ(st.name, "invalid_input");
  EXPECT_NE(st.reason.find("normalised"), std::string::npos) << st.reason;
  st = request("r-frame", s0, stamped(90, 50, 0, "base_link"));
  EXPECT_EQ(st.name, "invalid_input");
  EXPECT_NE(st.reason.find("frame"), std::string::npos) << st.reason;
  EXPECT_EQ(request("r-outside", s0, stamped(150, 50, 0)).name, "goal_outside_map");
  EXPECT_EQ(request("r-obstacle", s0, stamped(50, 30, 0)).name, "goal_in_collision");
  EXPECT_EQ(request("r-start-obstacle", stamped(50, 30, 0), g0).name, "start_in_collision");
  st = request("r-nopose", s0, g0, /*has_start=*/false);
  EXPECT_EQ(st.name, "invalid_input");
  EXPECT_NE(st.reason.find("no pose"), std::string::npos) << st.reason;

  // A good request still succeeds, and the published path satisfies the constraints.
  st = request("r-good", s0, g0);
  ASSERT_EQ(st.name, "ok") << st.reason;
  EXPECT_GT(st.points, 100u);
  bool got = false;
  for (int k = 0; k < 400 && !got; ++k) {
    void* s[1] = {nullptr};
    dds_sample_info_t in;
    const dds_return_t n = dds_take(path_, s, &in, 1, 1);
    if (n > 0 && in.valid_data) {
      const auto* m = static_cast<const nav_msgs_msg_dds__Path_*>(s[0]);
      const auto* ps = m->poses._buffer;
      const uint32_t len = m->poses._length;
      if (len > 0 &&
          std::hypot(ps[len - 1].pose.position.x - 90, ps[len - 1].pose.position.y - 50) < 1e-6) {
        got = true;
        EXPECT_EQ(len, st.points);
        for (uint32_t i = 0; i + 2 < len; ++i) {
          const double ax = ps[i + 1].pose.position.x - ps[i].pose.position.x;
          const double ay = ps[i + 1].pose.position.y - ps[i].pose.position.y;
          const double bx = ps[i + 2].pose.position.x - ps[i + 1].pose.position.x;
          const double by = ps[i + 2].pose.position.y - ps[i + 1].pose.position.y;
          const double la = std::hypot(ax, ay);
          ASSERT_LE(la, 1.0);
          const double k = std::atan2(std::abs(ax * by - ay * bx), ax * bx + ay * by) / la;
          ASSERT_LE(k, 0.2) << "point " << i + 1;
        }
      }
    }
    if (n > 0) dds_return_loan(path_, s, n);
    if (!got) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(got) << "no path ending at the goal received";
}

TEST_F(PlannerProcess, GoalPoseUsesTheRobotPose) {
  geometry_msgs_msg_dds__PoseWithCovarianceStamped_ pose{};
  pose.header.frame_id = const_cast<char*>("map");
  pose.pose.pose = ffrs::dds::pose_to_msg({10, 50, 0});
  ASSERT_GE(dds_write(pose_w_, &pose), 0);
  ASSERT_EQ(dds_wait_for_acks(pose_w_, DDS_SECS(10)), 0);
  auto goal = stamped(90, 10, -ffrs::kPi / 2);
  goal.header.stamp.sec = 1234;
  goal.header.stamp.nanosec = 5;
  ASSERT_GE(dds_write(goal_w_, &goal), 0);
  const Status st = wait_status("goal_pose/1234.000000005");
  EXPECT_EQ(st.name, "ok") << st.reason;
}

TEST_F(PlannerProcess, NewerRequestPreemptsOlderAndEveryRequestGetsAStatus) {
  send_map(100, 60, 1.0f, plant());
  EXPECT_EQ(wait_status("map").name, "accepted");
  // A burst of 20 requests for the same robot: all answered, the last one planned.
  std::vector<std::string> ids;
  for (int k = 0; k < 20; ++k) {
    ids.push_back("burst-" + std::to_string(k));
    ffrs_msgs_msg_dds__PlanRequest_ r{};
    r.request_id = const_cast<char*>(ids.back().c_str());
    r.robot_id = const_cast<char*>("");
    r.smoother = const_cast<char*>("");
    r.has_start = true;
    r.start = stamped(10, 10 + 0.1 * k, 0);
    r.goal = stamped(90, 50, ffrs::kPi);
    ASSERT_GE(dds_write(req_w_, &r), 0);
  }
  int superseded = 0;
  for (const auto& id : ids) {
    const Status st = wait_status(id);
    ASSERT_NE(st.name, "timeout") << id;
    if (id == ids.back()) {
      EXPECT_EQ(st.name, "ok") << st.reason;
    } else {
      EXPECT_TRUE(st.name == "superseded" || st.name == "ok") << id << ": " << st.name;
    }
    superseded += st.name == "superseded";
  }
  EXPECT_GT(superseded, 0);
  // The component is still alive and serving.
  EXPECT_EQ(request("after-burst", stamped(10, 10, 0), stamped(90, 50, 0)).name, "ok");
  EXPECT_EQ(kill(pid_, 0), 0);
}

TEST_F(PlannerProcess, MapUpdateDuringPlanningGivesAPathValidOnTheNewMap) {
  send_map(100, 60, 1.0f, plant());
  EXPECT_EQ(wait_status("map").name, "accepted");
  // The new map closes the lower road with a wall (x = 70..72, y = 0..19): a plan made on the
  // old map would cross it.
  std::vector<std::int8_t> updated = plant();
  for (int j = 0; j < 20; ++j)
    for (int i = 70; i < 73; ++i) updated[j * 100 + i] = 100;
  ffrs_msgs_msg_dds__PlanRequest_ r{};
  const std::string id = "during-map-update";
  r.request_id = const_cast<char*>(id.c_str());
  r.robot_id = const_cast<char*>("");
  r.smoother = const_cast<char*>("");
  r.has_start = true;
  r.start = stamped(10, 10, 0);
  r.goal = stamped(90, 10, ffrs::kPi);  // arriving westwards: a longer search
  ASSERT_GE(dds_write(req_w_, &r), 0);
  send_map(100, 60, 1.0f, updated);  // right behind the request
  const Status st = wait_status(id);
  ASSERT_NE(st.name, "timeout");
  const Status map_st = wait_status("map");
  ASSERT_EQ(map_st.name, "accepted");
  if (st.name != "ok") GTEST_SKIP() << "rejected: " << st.reason;  // rejected is allowed
  // The planner answers in order: when the update was accepted only after this answer, the
  // plan was made and published on the old map before the update existed for the planner.
  if (map_st.seq > st.seq) GTEST_SKIP() << "the map update arrived after the plan was done";
  // The published path must be collision-free on the NEW map.
  std::vector<std::uint8_t> cells(updated.size());
  for (std::size_t k = 0; k < cells.size(); ++k) cells[k] = updated[k] != 0;
  std::string err;
  auto ctx = std::make_shared<const ffrs::MapContext>(
      *ffrs::GridMap::create(100, 60, 1.0, {0, 0}, cells, &err));
  const ffrs::CollisionChecker checker(ctx, ffrs::Footprint{}, 0.0);
  bool got = false;
  for (int k = 0; k < 400 && !got; ++k) {
    void* s[1] = {nullptr};
    dds_sample_info_t in;
    const dds_return_t n = dds_take(path_, s, &in, 1, 1);
    if (n > 0 && in.valid_data) {
      const auto* m = static_cast<const nav_msgs_msg_dds__Path_*>(s[0]);
      const uint32_t len = m->poses._length;
      const auto* ps = m->poses._buffer;
      if (len > 1 &&
          std::hypot(ps[len - 1].pose.position.x - 90, ps[len - 1].pose.position.y - 10) < 1e-6) {
        got = true;
        for (uint32_t i = 0; i + 1 < len; ++i)
          ASSERT_TRUE(checker.segment_free({ps[i].pose.position.x, ps[i].pose.position.y},
                                           {ps[i + 1].pose.position.x, ps[i + 1].pose.position.y},
                                           0.05))
              << "segment " << i << " collides with the updated map";
      }
    }
    if (n > 0) dds_return_loan(path_, s, n);
    if (!got) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(got);
}

}  // namespace
