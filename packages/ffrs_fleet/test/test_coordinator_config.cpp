// Coordinator configuration: the shipped file, unknown keys, bad values, vehicle profiles.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ffrs_fleet/coordinator_config.hpp"

namespace ff = ffrs::fleet;

namespace {

const std::string kConfigDir = FFRS_FLEET_CONFIG_DIR;

std::string parse_error(const std::string& yaml, const std::string& base_dir = "") {
  ff::CoordinatorConfig cfg;
  std::string err;
  EXPECT_FALSE(ff::parse_coordinator_config(yaml, &cfg, &err, base_dir)) << yaml;
  return err;
}

}  // namespace

TEST(CoordinatorConfig, ShippedFileLoads) {
  ff::CoordinatorConfig cfg;
  std::string err;
  ASSERT_TRUE(ff::load_coordinator_config(kConfigDir + "/coordinator.yaml", &cfg, &err)) << err;
  EXPECT_EQ(cfg.domain_id, 0);
  EXPECT_EQ(cfg.frame_id, "map");
  EXPECT_DOUBLE_EQ(cfg.map_wait, 5.0);
  EXPECT_EQ(cfg.topics.mission, "ffrs/mission");
  EXPECT_EQ(cfg.topics.laid_hose, "hose/laid_hose");
  EXPECT_DOUBLE_EQ(cfg.mission.shooter_robot.footprint.length, 3.0);
  EXPECT_DOUBLE_EQ(cfg.mission.hose_robot.kappa_max, 0.2);
  EXPECT_DOUBLE_EQ(cfg.mission.rollback_time_budget, 0.5);
}

TEST(CoordinatorConfig, DefaultTopicsComeFromTheTopicTable) {
  const ff::CoordinatorConfig cfg;
  EXPECT_EQ(cfg.topics.mission, ffrs::topics::kMission.name);
  EXPECT_EQ(cfg.topics.mission_status, ffrs::topics::kMissionStatus.name);
  EXPECT_EQ(cfg.topics.schedule, ffrs::topics::kSchedule.name);
  EXPECT_EQ(cfg.topics.map, ffrs::topics::kMap.name);
  EXPECT_EQ(cfg.topics.shooter_pose, ffrs::topics::kShooterPose.name);
  EXPECT_EQ(cfg.topics.hose_pose, ffrs::topics::kHosePose.name);
  EXPECT_EQ(cfg.topics.shooter_plan, ffrs::topics::kShooterPlan.name);
  EXPECT_EQ(cfg.topics.hose_plan, ffrs::topics::kHosePlan.name);
  EXPECT_EQ(cfg.topics.rollback_plan, ffrs::topics::kRollbackPlan.name);
  EXPECT_EQ(cfg.topics.laid_hose, ffrs::topics::kLaidHose.name);
}

TEST(CoordinatorConfig, ValuesAreRead) {
  ff::CoordinatorConfig cfg;
  std::string err;
  ASSERT_TRUE(
      ff::parse_coordinator_config("dds: {domain_id: 7, topic_prefix: 'a/', map_wait: 1.5}\n"
                                   "topics: {mission: m/in}\n"
                                   "shooter: {length: 4.0, kappa_max: 0.15}\n"
                                   "mission: {source_headings: 8}\n"
                                   "state_file: /tmp/x\n",
                                   &cfg, &err))
      << err;
  EXPECT_EQ(cfg.domain_id, 7);
  EXPECT_EQ(cfg.topic_prefix, "a/");
  EXPECT_DOUBLE_EQ(cfg.map_wait, 1.5);
  EXPECT_EQ(cfg.topics.mission, "m/in");
  EXPECT_DOUBLE_EQ(cfg.mission.shooter_robot.footprint.length, 4.0);
  EXPECT_DOUBLE_EQ(cfg.mission.shooter_robot.kappa_max, 0.15);
  EXPECT_EQ(cfg.mission.source_headings, 8);
  EXPECT_EQ(cfg.state_file, "/tmp/x");
}

TEST(CoordinatorConfig, UnknownKeysAreRejected) {
  EXPECT_NE(parse_error("colour: red\n").find("colour"), std::string::npos);
  EXPECT_NE(parse_error("mission: {gap_marign: 1}\n").find("gap_marign"), std::string::npos);
  EXPECT_NE(parse_error("shooter: {lenght: 3}\n").find("lenght"), std::string::npos);
}

TEST(CoordinatorConfig, BadValuesAreRejected) {
  EXPECT_NE(parse_error("dds: {domain_id: 300}\n").find("dds.domain_id"), std::string::npos);
  EXPECT_NE(parse_error("dds: {map_wait: -1}\n").find("dds.map_wait"), std::string::npos);
  EXPECT_NE(parse_error("dds: {domain_id: seven}\n").find("domain_id"), std::string::npos);
  EXPECT_NE(parse_error("topics: {map: '/map/'}\n").find("topics.map"), std::string::npos);
  EXPECT_NE(parse_error("shooter: {length: -3}\n").find("shooter.length"), std::string::npos);
  EXPECT_NE(parse_error("mission: {source_headings: 0}\n").find("source_headings"),
            std::string::npos);
  EXPECT_NE(parse_error("dds: [1, 2\n").find("YAML"), std::string::npos);
}

TEST(CoordinatorConfig, RobotsFromVehicleProfiles) {
  ff::CoordinatorConfig cfg;
  std::string err;
  ASSERT_TRUE(
      ff::parse_coordinator_config("shooter: {profile: profiles/water_shooter.yaml}\n"
                                   "hose: {profile: profiles/hose_extension.yaml}\n",
                                   &cfg, &err, kConfigDir))
      << err;
  EXPECT_DOUBLE_EQ(cfg.mission.shooter_robot.footprint.length, 3.0);
  EXPECT_DOUBLE_EQ(cfg.mission.shooter_robot.footprint.width, 2.0);
  EXPECT_DOUBLE_EQ(cfg.mission.shooter_robot.footprint.rear_overhang, 0.5);
  EXPECT_DOUBLE_EQ(cfg.mission.hose_robot.kappa_max, 0.2);
}

TEST(CoordinatorConfig, ProfileErrorsNameTheKey) {
  EXPECT_NE(parse_error("hose: {profile: profiles/no_such_robot.yaml}\n", kConfigDir)
                .find("hose.profile"),
            std::string::npos);
  const std::string both =
      parse_error("shooter: {profile: profiles/water_shooter.yaml, length: 4}\n", kConfigDir);
  EXPECT_NE(both.find("shooter.profile"), std::string::npos) << both;
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
}

TEST(CoordinatorConfig, ShippedFireSectionHasTheDefaults) {
  ff::CoordinatorConfig cfg;
  std::string err;
  ASSERT_TRUE(ff::load_coordinator_config(kConfigDir + "/coordinator.yaml", &cfg, &err)) << err;
  const ffrs::coordinator::FireParams d;
  const auto& f = cfg.mission.fire;
  EXPECT_DOUBLE_EQ(f.range_min, d.range_min);
  EXPECT_DOUBLE_EQ(f.range_max, d.range_max);
  EXPECT_DOUBLE_EQ(f.yaw_range, d.yaw_range);
  EXPECT_DOUBLE_EQ(f.cannon_offset, d.cannon_offset);
  EXPECT_DOUBLE_EQ(f.radiant_fraction, d.radiant_fraction);
  EXPECT_DOUBLE_EQ(f.hrr_per_area, d.hrr_per_area);
  EXPECT_DOUBLE_EQ(f.robot_heat_limit, d.robot_heat_limit);
  EXPECT_DOUBLE_EQ(f.hose_heat_limit, d.hose_heat_limit);
  EXPECT_DOUBLE_EQ(f.wind_min_speed, d.wind_min_speed);
  EXPECT_DOUBLE_EQ(f.downwind_half_angle, d.downwind_half_angle);
  EXPECT_DOUBLE_EQ(f.los_margin, d.los_margin);
  EXPECT_DOUBLE_EQ(f.ring_step, d.ring_step);
  EXPECT_DOUBLE_EQ(f.bearing_step, d.bearing_step);
  ASSERT_EQ(f.heading_offsets.size(), d.heading_offsets.size());
  for (std::size_t k = 0; k < d.heading_offsets.size(); ++k)
    EXPECT_DOUBLE_EQ(f.heading_offsets[k], d.heading_offsets[k]);
  EXPECT_DOUBLE_EQ(f.heat_weight, d.heat_weight);
  EXPECT_EQ(f.max_full_plans, d.max_full_plans);
  EXPECT_DOUBLE_EQ(f.candidate_time_budget, d.candidate_time_budget);
  EXPECT_EQ(f.exhaustive, d.exhaustive);
}

TEST(CoordinatorConfig, FireKeysAreReadWithAnglesInDegrees) {
  ff::CoordinatorConfig cfg;
  std::string err;
  ASSERT_TRUE(ff::parse_coordinator_config(
      "fire:\n"
      "  range_min: 8\n  range_max: 40\n  yaw_range_deg: 90\n  cannon_offset: 1.5\n"
      "  radiant_fraction: 0.35\n  hrr_per_area: 500\n  robot_heat_limit: 10\n"
      "  hose_heat_limit: 5\n  wind_min_speed: 2\n  downwind_half_angle_deg: 30\n"
      "  los_margin: 2\n  ring_step: 4\n  bearing_step_deg: 15\n"
      "  heading_offsets_deg: [0, -45, 45, 90]\n  heat_weight: 3\n  max_full_plans: 6\n"
      "  candidate_time_budget: 0.25\n  exhaustive: true\n",
      &cfg, &err))
      << err;
  const auto& f = cfg.mission.fire;
  EXPECT_DOUBLE_EQ(f.range_min, 8);
  EXPECT_DOUBLE_EQ(f.range_max, 40);
  EXPECT_NEAR(f.yaw_range, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(f.cannon_offset, 1.5);
  EXPECT_DOUBLE_EQ(f.radiant_fraction, 0.35);
  EXPECT_DOUBLE_EQ(f.hrr_per_area, 500);
  EXPECT_DOUBLE_EQ(f.robot_heat_limit, 10);
  EXPECT_DOUBLE_EQ(f.hose_heat_limit, 5);
  EXPECT_DOUBLE_EQ(f.wind_min_speed, 2);
  EXPECT_NEAR(f.downwind_half_angle, M_PI / 6, 1e-12);
  EXPECT_DOUBLE_EQ(f.los_margin, 2);
  EXPECT_DOUBLE_EQ(f.ring_step, 4);
  EXPECT_NEAR(f.bearing_step, M_PI / 12, 1e-12);
  ASSERT_EQ(f.heading_offsets.size(), 4u);
  EXPECT_NEAR(f.heading_offsets[1], -M_PI / 4, 1e-12);
  EXPECT_NEAR(f.heading_offsets[3], M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(f.heat_weight, 3);
  EXPECT_EQ(f.max_full_plans, 6);
  EXPECT_DOUBLE_EQ(f.candidate_time_budget, 0.25);
  EXPECT_TRUE(f.exhaustive);
  // Keys left out keep their defaults.
  ASSERT_TRUE(ff::parse_coordinator_config("fire: {range_max: 50}\n", &cfg, &err)) << err;
}

TEST(CoordinatorConfig, BadFireKeysAreRejectedByName) {
  auto has = [](const std::string& yaml, const char* what) {
    const std::string e = parse_error(yaml);
    EXPECT_NE(e.find(what), std::string::npos) << yaml << " -> " << e;
  };
  has("fire: {range_mx: 5}\n", "fire.range_mx");
  has("fire: {yaw_range: 1.0}\n", "fire.yaw_range");  // radians are not a key
  has("fire: {yaw_range_deg: 0}\n", "fire.yaw_range_deg");
  has("fire: {yaw_range_deg: 200}\n", "fire.yaw_range_deg");
  has("fire: {yaw_range_deg: .nan}\n", "fire.yaw_range_deg");
  has("fire: {downwind_half_angle_deg: 180}\n", "fire.downwind_half_angle_deg");
  has("fire: {bearing_step_deg: 0.1}\n", "fire.bearing_step_deg");
  has("fire: {heading_offsets_deg: []}\n", "fire.heading_offsets_deg");
  has("fire: {heading_offsets_deg: 30}\n", "fire.heading_offsets_deg");
  has("fire: {heading_offsets_deg: [0, x]}\n", "fire.heading_offsets_deg");
  has("fire: {heading_offsets_deg: [0, 270]}\n", "fire.heading_offsets_deg");
  has("fire: {range_min: 70}\n", "fire.range_min");  // above range_max 60
  has("fire: {radiant_fraction: 1.5}\n", "fire.radiant_fraction");
  has("fire: {hrr_per_area: 0}\n", "fire.hrr_per_area");
  has("fire: {robot_heat_limit: -1}\n", "robot_heat_limit");
  has("fire: {los_margin: -1}\n", "fire.los_margin");
  has("fire: {max_full_plans: 0}\n", "fire.max_full_plans");
  has("fire: {candidate_time_budget: 0}\n", "fire.candidate_time_budget");
  has("fire: {exhaustive: maybe}\n", "fire.exhaustive");
}

TEST(CoordinatorConfig, WithoutPairsOnePairOnTheClassicTopics) {
  ff::CoordinatorConfig cfg;
  std::string err;
  ASSERT_TRUE(ff::load_coordinator_config(kConfigDir + "/coordinator.yaml", &cfg, &err)) << err;
  ASSERT_EQ(cfg.pairs.size(), 1u);
  const ff::PairConfig& p = cfg.pairs[0];
  EXPECT_EQ(p.spec.id, "pair1");
  EXPECT_EQ(p.topics.shooter_pose, "shooter/pose");
  EXPECT_EQ(p.topics.hose_pose, "hose/pose");
  EXPECT_EQ(p.topics.laid_hose, "hose/laid_hose");
  EXPECT_EQ(p.topics.schedule, "ffrs/schedule");
  // A later parse (the command line's --domain) keeps the pair.
  ASSERT_TRUE(ff::parse_coordinator_config("dds: {domain_id: 7}\n", &cfg, &err)) << err;
  EXPECT_EQ(cfg.pairs.size(), 1u);
}

TEST(CoordinatorConfig, PairsWithIdsProfilesAndTopicsPerRobot) {
  ff::CoordinatorConfig cfg;
  std::string err;
  const std::string yaml =
      "shooter: {length: 3.2, width: 2.0, rear_overhang: 0.5, kappa_max: 0.2}\n"
      "fleet: {hose_keepout: 0.5, deviation_limit: 3.0, objective: worst}\n"
      "pairs:\n"
      "  - {id: alpha, shooter: {id: s1}, hose: {id: h1}}\n"
      "  - id: bravo\n"
      "    shooter: {id: s2, profile: profiles/water_shooter.yaml}\n"
      "    hose: {id: h2, length: 4.0, width: 2.2, rear_overhang: 0.6, kappa_max: 0.18}\n";
  ASSERT_TRUE(ff::parse_coordinator_config(yaml, &cfg, &err, kConfigDir)) << err;
  ASSERT_EQ(cfg.pairs.size(), 2u);
  EXPECT_EQ(cfg.pairs[0].spec.id, "alpha");
  EXPECT_DOUBLE_EQ(cfg.pairs[0].spec.shooter_robot.footprint.length, 3.2);  // top-level default
  EXPECT_EQ(cfg.pairs[0].topics.shooter_pose, "s1/pose");
  EXPECT_EQ(cfg.pairs[0].topics.hose_plan, "h1/plan");
  EXPECT_EQ(cfg.pairs[0].topics.rollback_plan, "h1/rollback_plan");
  EXPECT_EQ(cfg.pairs[0].topics.schedule, "alpha/schedule");
  EXPECT_DOUBLE_EQ(cfg.pairs[1].spec.hose_robot.footprint.length, 4.0);
  EXPECT_DOUBLE_EQ(cfg.pairs[1].spec.hose_robot.kappa_max, 0.18);
  EXPECT_DOUBLE_EQ(cfg.fleet.hose_keepout, 0.5);
  EXPECT_DOUBLE_EQ(cfg.fleet.deviation_limit, 3.0);
  EXPECT_EQ(cfg.fleet.objective, ffrs::coordinator::AssignObjective::kWorst);
  EXPECT_TRUE(cfg.pairs_listed);
  ASSERT_TRUE(ff::parse_coordinator_config("dds: {domain_id: 7}\n", &cfg, &err)) << err;
  EXPECT_EQ(cfg.pairs.size(), 2u);
}

TEST(CoordinatorConfig, BadPairsAreNamed) {
  EXPECT_NE(parse_error("pairs: []\n").find("pairs"), std::string::npos);
  EXPECT_NE(
      parse_error("pairs:\n  - {id: a, shooter: {id: s}, hose: {id: s}}\n").find("different ids"),
      std::string::npos);
  EXPECT_NE(parse_error("pairs:\n  - {id: a, shooter: {id: s1}, hose: {id: h1}}\n"
                        "  - {id: a, shooter: {id: s2}, hose: {id: h2}}\n")
                .find("used by another pair"),
            std::string::npos);
  EXPECT_NE(parse_error("pairs:\n  - {id: a, shooter: {id: s1}, hose: {id: h1}}\n"
                        "  - {id: b, shooter: {id: h1}, hose: {id: h2}}\n")
                .find("robot id 'h1'"),
            std::string::npos);
  EXPECT_NE(parse_error("pairs:\n  - {id: a, shooter: {}, hose: {id: h1}}\n").find("shooter.id"),
            std::string::npos);
  EXPECT_NE(parse_error("pairs:\n  - {id: a, shooter: {id: s1, colour: red}, hose: {id: h1}}\n")
                .find("colour"),
            std::string::npos);
  EXPECT_NE(parse_error("fleet: {objective: fastest}\n").find("fleet.objective"),
            std::string::npos);
  EXPECT_NE(parse_error("fleet: {deviation_limit: 0}\n").find("deviation_limit"),
            std::string::npos);
  EXPECT_NE(parse_error("fleet: {pose_type: Odometry}\n").find("fleet.pose_type"),
            std::string::npos);
  ff::CoordinatorConfig cfg;
  std::string err;
  ASSERT_TRUE(
      ff::parse_coordinator_config("fleet: {pose_type: PoseWithCovarianceStamped}\n", &cfg, &err))
      << err;
  EXPECT_TRUE(cfg.pose_with_covariance);
  ASSERT_TRUE(ff::parse_coordinator_config("fleet: {objective: worst}\n", &cfg, &err)) << err;
  ASSERT_TRUE(ff::parse_coordinator_config("dds: {domain_id: 7}\n", &cfg, &err)) << err;
  EXPECT_TRUE(cfg.pose_with_covariance);  // a later parse keeps what an earlier one set
  EXPECT_EQ(cfg.fleet.objective, ffrs::coordinator::AssignObjective::kWorst);
}
