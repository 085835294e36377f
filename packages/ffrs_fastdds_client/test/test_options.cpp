// Command-line parsing of ffrs_fastdds_client.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ffrs_fastdds_client/client.hpp"

namespace {

namespace fc = ffrs::fastdds_client;

std::optional<fc::ClientOptions> parse(std::vector<const char*> args, std::string* error) {
  args.insert(args.begin(), "ffrs_fastdds_client");
  return fc::parse_args(static_cast<int>(args.size()), args.data(), error);
}

TEST(Options, PoseParsingTakesDegrees) {
  ffrs::Pose2D p;
  std::string error;
  ASSERT_TRUE(fc::parse_pose("1.5,-2,90", &p, &error)) << error;
  EXPECT_EQ(p.x, 1.5);
  EXPECT_EQ(p.y, -2.0);
  EXPECT_NEAR(p.yaw, ffrs::kPi / 2.0, 1e-15);
  for (const char* bad : {"", "1,2", "1,2,3,4", "1,,3", "1,2,x", "1,2,3,", "nan,0,0", "1,2,inf"}) {
    EXPECT_FALSE(fc::parse_pose(bad, &p, &error)) << bad;
  }
}

TEST(Options, FullCommandLine) {
  std::string error;
  const auto o = parse({"--map", "m.yaml", "--start", "1,2,0", "--goal", "3,4,180", "--domain",
                        "42", "--prefix", "t1/", "--timeout", "2.5", "--request-id", "r1",
                        "--path-out", "p.csv", "--robot-id", "truck", "--smoother", "proposed",
                        "--time-budget", "1.5"},
                       &error);
  ASSERT_TRUE(o) << error;
  EXPECT_EQ(o->map_yaml, "m.yaml");
  EXPECT_EQ(o->start.x, 1.0);
  EXPECT_EQ(o->goal.y, 4.0);
  EXPECT_NEAR(o->goal.yaw, ffrs::kPi, 1e-15);
  EXPECT_EQ(o->domain, 42);
  EXPECT_EQ(o->prefix, "t1/");
  EXPECT_EQ(o->timeout_s, 2.5);
  EXPECT_EQ(o->request_id, "r1");
  EXPECT_EQ(o->path_out, "p.csv");
  EXPECT_EQ(o->robot_id, "truck");
  EXPECT_EQ(o->smoother, "proposed");
  EXPECT_EQ(o->time_budget_s, 1.5);
  EXPECT_FALSE(o->use_goal_pose);
}

TEST(Options, DefaultsAndErrors) {
  std::string error;
  const auto o = parse({"--map", "m.yaml", "--start", "1,2,0", "--goal", "3,4,0"}, &error);
  ASSERT_TRUE(o) << error;
  EXPECT_EQ(o->domain, 0);
  EXPECT_EQ(o->prefix, "");
  EXPECT_EQ(o->timeout_s, 20.0);
  EXPECT_TRUE(o->request_id.empty());

  EXPECT_FALSE(parse({"--start", "1,2,0", "--goal", "3,4,0"}, &error));
  EXPECT_NE(error.find("--map"), std::string::npos);
  EXPECT_FALSE(parse({"--map", "m.yaml", "--goal", "3,4,0"}, &error));
  EXPECT_FALSE(parse({"--map", "m.yaml", "--start", "1,2,0"}, &error));
  EXPECT_FALSE(parse({"--map", "m.yaml", "--start", "1,2,0", "--goal", "3,4,0", "--domain",
                      "300"},
                     &error));
  EXPECT_FALSE(parse({"--map", "m.yaml", "--start", "1,2,0", "--goal", "3,4,0", "--timeout",
                      "0"},
                     &error));
  EXPECT_FALSE(parse({"--map", "m.yaml", "--start", "1,2,0", "--goal", "3,4,0", "--bogus"},
                     &error));
  EXPECT_FALSE(parse({"--map"}, &error));
  EXPECT_FALSE(parse({"--map", "m.yaml", "--start", "1,2,0", "--goal", "3,4,0",
                      "--use-goal-pose", "--request-id", "x"},
                     &error));
  const auto help = parse({"--help"}, &error);
  ASSERT_TRUE(help);
  EXPECT_TRUE(help->help);
  EXPECT_NE(fc::usage().find("FASTRTPS_DEFAULT_PROFILES_FILE"), std::string::npos);
}

}  // namespace
