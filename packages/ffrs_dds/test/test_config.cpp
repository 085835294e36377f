// Configuration: defaults, the shipped file, and start-up errors that name the key.
#include <gtest/gtest.h>

#include "ffrs_dds/planner_config.hpp"

namespace ffrs::dds {
namespace {

TEST(PlannerConfig, ShippedFileLoads) {
  PlannerNodeConfig cfg;
  std::string err;
  ASSERT_TRUE(load_planner_config(FFRS_DEFAULT_CONFIG, &cfg, &err)) << err;
  EXPECT_EQ(cfg.robot_id, "shooter");
  EXPECT_EQ(cfg.topics.goal, "goal_pose");
  EXPECT_DOUBLE_EQ(cfg.planner.robot.kappa_max, 0.2);
  EXPECT_EQ(cfg.planner.smoother.mode, SmootherMode::kProposed);
}

TEST(PlannerConfig, ValuesAreApplied) {
  PlannerNodeConfig cfg;
  std::string err;
  ASSERT_TRUE(parse_planner_config(
      "dds: {domain_id: 7, topic_prefix: 'a/'}\nrobot: {length: 11, width: 3.4, kappa_max: 0.111}\n"
      "planner: {search: {time_budget: 0.5}, smoother: {mode: original}}\n",
      &cfg, &err))
      << err;
  EXPECT_EQ(cfg.domain_id, 7);
  EXPECT_EQ(cfg.topic_prefix, "a/");
  EXPECT_DOUBLE_EQ(cfg.planner.robot.footprint.length, 11);
  EXPECT_DOUBLE_EQ(cfg.planner.search.time_budget, 0.5);
  EXPECT_EQ(cfg.planner.smoother.mode, SmootherMode::kOriginal);
  EXPECT_TRUE(cfg.qos.map.transient_local);  // default kept
  ASSERT_TRUE(parse_planner_config(
      "qos: {goal: {reliability: best_effort, depth: 5}, plan: {durability: volatile}}", &cfg,
      &err))
      << err;
  EXPECT_FALSE(cfg.qos.goal.reliable);
  EXPECT_EQ(cfg.qos.goal.depth, 5);
  EXPECT_FALSE(cfg.qos.plan.transient_local);
}

struct BadCase {
  const char* yaml;
  const char* key;
};

TEST(PlannerConfig, ErrorsNameTheKey) {
  const BadCase cases[] = {
      {"planner: {serch: {time_budget: 1}}", "planner.serch"},
      {"robot: {lenght: 3}", "robot.lenght"},
      {"bogus: 1", "bogus"},
      {"robot: {kappa_max: -0.2}", "robot.kappa_max"},
      {"robot: {width: abc}", "robot.width"},
      {"planner: {search: {time_budget: 0}}", "planner.search.time_budget"},
      {"planner: {path_spacing: 3}", "planner.path_spacing"},
      {"planner: {smoother: {mode: fancy}}", "planner.smoother.mode"},
      {"dds: {domain_id: 999}", "dds.domain_id"},
      {"topics: {map: 'bad topic'}", "topics.map"},
      {"topics: {robot_pose_type: Odometry}", "topics.robot_pose_type"},
      {"map_limits: {occupied_threshold: 0}", "map_limits.occupied_threshold"},
      {"planner: {search: {heading_bins: 2}}", "planner.search.heading_bins"},
      {"qos: {map: {durability: forever}}", "qos.map.durability"},
      {"qos: {plan_status: {depth: 0}}", "qos.plan_status.depth"},
      {"qos: {goal: {reliability: maybe}}", "qos.goal.reliability"},
      {"qos: {plan: {deadline: 1}}", "qos.plan.deadline"},
  };
  for (const BadCase& c : cases) {
    PlannerNodeConfig cfg;
    std::string err;
    EXPECT_FALSE(parse_planner_config(c.yaml, &cfg, &err)) << c.yaml;
    EXPECT_NE(err.find(std::string("'") + c.key + "'"), std::string::npos)
        << c.yaml << " -> " << err;
  }
}

TEST(PlannerConfig, SyntaxErrorAndMissingFile) {
  PlannerNodeConfig cfg;
  std::string err;
  EXPECT_FALSE(parse_planner_config("robot: [1, 2", &cfg, &err));
  EXPECT_NE(err.find("YAML"), std::string::npos);
  EXPECT_FALSE(load_planner_config("/nonexistent/planner.yaml", &cfg, &err));
  EXPECT_NE(err.find("/nonexistent/planner.yaml"), std::string::npos);
}

}  // namespace
}  // namespace ffrs::dds
