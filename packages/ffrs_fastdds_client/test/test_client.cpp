// ffrs_fastdds_client (a separate process, Fast DDS) against the fake planner (this process,
// Cyclone DDS C API), on loopback with one domain id per test.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fake_planner.hpp"
#include "ffrs_core/grid_map.hpp"
#include "ffrs_io/map_io.hpp"

namespace {

namespace fs = std::filesystem;
using ffrs_test::FakePlanner;
using ffrs_test::FakePlannerConfig;

void require_loopback_env() {
  // overwrite = 0: ctest's ENVIRONMENT (same files) wins when set.
  setenv("CYCLONEDDS_URI", "file://" FFRS_CYCLONE_XML, 0);
  setenv("FASTRTPS_DEFAULT_PROFILES_FILE", FFRS_FASTDDS_XML, 0);
}

struct RunResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
  double seconds = 0.0;
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

RunResult run_client(const std::vector<std::string>& args) {
  std::string cmd = quote(FFRS_CLIENT_BIN);
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " 2>&1";
  RunResult r;
  const auto t0 = std::chrono::steady_clock::now();
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[512];
  while (std::fgets(buf, sizeof(buf), p) != nullptr) r.output += buf;
  const int status = pclose(p);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// 6 x 4 map, 0.5 m cells, origin (1, -2); blocked: the bottom-right cell and the top row's
/// first two cells.
struct TestMap {
  std::string yaml;
  std::vector<std::int8_t> expected_data;
};

TestMap write_test_map(const std::string& name) {
  const int w = 6;
  const int h = 4;
  std::vector<std::uint8_t> cells(w * h, 0);
  cells[5] = 1;          // (5, 0)
  cells[3 * w + 0] = 1;  // (0, 3)
  cells[3 * w + 1] = 1;  // (1, 3)
  std::string error;
  const auto map = ffrs::GridMap::create(w, h, 0.5, {1.0, -2.0}, cells, &error);
  EXPECT_TRUE(map) << error;
  fs::create_directories(FFRS_TEST_TMP_DIR);
  TestMap t;
  t.yaml = std::string(FFRS_TEST_TMP_DIR) + "/" + name + ".yaml";
  EXPECT_TRUE(ffrs::io::save_map_yaml(*map, t.yaml, &error)) << error;
  for (std::uint8_t c : cells) t.expected_data.push_back(c ? 100 : 0);
  return t;
}

std::vector<std::string> base_args(const TestMap& map, int domain, const std::string& prefix) {
  return {"--map",   map.yaml,     "--domain", std::to_string(domain), "--prefix",  prefix,
          "--start", "1.5,-1.5,0", "--goal",   "3.5,0.5,90",           "--timeout", "15"};
}

TEST(ClientFakePlanner, PlanRequestRoundTrip) {
  require_loopback_env();
  const auto map = write_test_map("round_trip");
  FakePlanner planner({73, "t1/", false});
  ASSERT_TRUE(planner.started()) << planner.error();
  const std::string csv = std::string(FFRS_TEST_TMP_DIR) + "/round_trip_path.csv";
  fs::remove(csv);
  auto args = base_args(map, 73, "t1/");
  args.insert(args.end(), {"--request-id", "req-1", "--path-out", csv, "--robot-id", "r7",
                           "--smoother", "proposed", "--time-budget", "2.5"});
  const auto r = run_client(args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "request_id: req-1\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "status: ok\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "reason: (none)\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "length: 2.828 m\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "points: 2\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "path poses: 2\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "path ends at goal: yes\n")) << r.output;
  EXPECT_LT(r.seconds, 10.0);
  std::printf("client output (%.2f s):\n%s", r.seconds, r.output.c_str());

  // The map as nav_msgs expects it.
  const auto m = planner.map();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->width, 6u);
  EXPECT_EQ(m->height, 4u);
  EXPECT_EQ(m->resolution, 0.5f);
  EXPECT_EQ(m->origin_x, 1.0);
  EXPECT_EQ(m->origin_y, -2.0);
  EXPECT_EQ(m->origin_qw, 1.0);
  EXPECT_EQ(m->frame_id, "map");
  EXPECT_EQ(m->data, map.expected_data);

  // The request.
  const auto reqs = planner.requests();
  ASSERT_EQ(reqs.size(), 1u);
  EXPECT_EQ(reqs[0].source, "plan_request");
  EXPECT_EQ(reqs[0].request_id, "req-1");
  EXPECT_TRUE(reqs[0].has_start);
  EXPECT_EQ(reqs[0].start.x, 1.5);
  EXPECT_EQ(reqs[0].start.y, -1.5);
  EXPECT_NEAR(reqs[0].start.yaw, 0.0, 1e-12);
  EXPECT_EQ(reqs[0].goal.x, 3.5);
  EXPECT_EQ(reqs[0].goal.y, 0.5);
  EXPECT_EQ(reqs[0].start_frame, "map");
  EXPECT_EQ(reqs[0].goal_frame, "map");
  EXPECT_NEAR(reqs[0].goal_qz, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(reqs[0].goal_qw, std::sqrt(0.5), 1e-12);

  // The path file.
  std::ifstream in(csv);
  ASSERT_TRUE(in.good());
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(),
            "seq,x,y,yaw\n"
            "0,1.500000,-1.500000,0.000000\n"
            "1,3.500000,0.500000,1.570796\n");
}

TEST(ClientFakePlanner, GoalPoseMode) {
  require_loopback_env();
  const auto map = write_test_map("goal_pose");
  FakePlanner planner({74, "t2/", false});
  ASSERT_TRUE(planner.started()) << planner.error();
  auto args = base_args(map, 74, "t2/");
  args.push_back("--use-goal-pose");
  const auto r = run_client(args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "request_id: goal_pose/")) << r.output;
  EXPECT_TRUE(contains(r.output, "status: ok\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "path ends at goal: yes\n")) << r.output;
  EXPECT_EQ(planner.initial_poses(), 1);
  const auto reqs = planner.requests();
  ASSERT_EQ(reqs.size(), 1u);
  EXPECT_EQ(reqs[0].source, "goal_pose");
  EXPECT_TRUE(contains(r.output, "request_id: " + reqs[0].request_id + "\n")) << r.output;
  EXPECT_TRUE(reqs[0].has_start);
  EXPECT_EQ(reqs[0].start.x, 1.5);
  EXPECT_EQ(reqs[0].goal.x, 3.5);
  EXPECT_EQ(reqs[0].goal_frame, "map");
}

TEST(ClientFakePlanner, FailureStatusExitsOne) {
  require_loopback_env();
  const auto map = write_test_map("failure");
  FakePlanner planner({75, "t3/", false});
  ASSERT_TRUE(planner.started()) << planner.error();
  auto args = base_args(map, 75, "t3/");
  args[9] = "-3.5,0.5,90";  // --goal: the fake planner calls x < 0 a collision
  ASSERT_EQ(args[8], "--goal");
  const auto r = run_client(args);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "status: goal_in_collision\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "reason: goal cell is blocked\n")) << r.output;
  EXPECT_FALSE(contains(r.output, "path poses:")) << r.output;
}

TEST(ClientFakePlanner, StatusBeforePathStillGetsThePath) {
  require_loopback_env();
  const auto map = write_test_map("status_first");
  FakePlanner planner({77, "t5/", true});
  ASSERT_TRUE(planner.started()) << planner.error();
  const auto r = run_client(base_args(map, 77, "t5/"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "path poses: 2\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "path ends at goal: yes\n")) << r.output;
}

TEST(ClientFakePlanner, TimeoutWithoutPlanner) {
  require_loopback_env();
  const auto map = write_test_map("timeout");
  auto args = base_args(map, 76, "t4/");
  args[11] = "1";  // --timeout
  ASSERT_EQ(args[10], "--timeout");
  const auto r = run_client(args);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "timeout: no status received\n")) << r.output;
  EXPECT_LT(r.seconds, 5.0);
}

TEST(ClientFakePlanner, PrefixIsolatesTopics) {
  require_loopback_env();
  const auto map = write_test_map("prefix");
  FakePlanner planner({78, "a/", false});
  ASSERT_TRUE(planner.started()) << planner.error();
  auto args = base_args(map, 78, "b/");
  args[11] = "1.5";
  const auto r = run_client(args);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "no planner subscribed to rt/b/map")) << r.output;
  EXPECT_FALSE(planner.map());
  EXPECT_TRUE(planner.requests().empty());
}

TEST(ClientFakePlanner, BadArgumentsAndMissingMap) {
  require_loopback_env();
  auto r = run_client({"--map"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "usage:")) << r.output;
  r = run_client({"--map", "/nonexistent/map.yaml", "--start", "0,0,0", "--goal", "1,1,0",
                  "--domain", "79", "--timeout", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "cannot load map")) << r.output;
  r = run_client({"--help"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "FASTRTPS_DEFAULT_PROFILES_FILE")) << r.output;
}

// Mission mode without a coordinator: a clear timeout within the deadline, and bad input
// (missing map, bad arguments) refused before any DDS traffic.
TEST(ClientMission, TimeoutWithoutCoordinator) {
  require_loopback_env();
  const auto r = run_client({"--mission", "--target", "10,5,0", "--source", "1,1", "--domain", "45",
                             "--prefix", "nocoord/", "--timeout", "1"});
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "timeout: no coordinator found\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "no coordinator subscribed to rt/nocoord/ffrs/mission"))
      << r.output;
  EXPECT_LT(r.seconds, 5.0);
}

TEST(ClientMission, BadInput) {
  require_loopback_env();
  auto r = run_client({"--mission", "--target", "10,5,0", "--source", "1,1", "--map",
                       "/nonexistent/map.yaml", "--domain", "45", "--timeout", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "cannot load map")) << r.output;
  r = run_client({"--mission", "--target", "10,5", "--source", "1,1"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--target")) << r.output;
  EXPECT_TRUE(contains(r.output, "usage:")) << r.output;
  r = run_client({"--mission", "--target", "10,5,0", "--source", "1,1", "--out",
                  "/proc/ffrs_no_such_dir/out", "--domain", "45", "--timeout", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "cannot create the output folder")) << r.output;
}

}  // namespace
