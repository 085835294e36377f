// The one validation of a received mission: id, content, limits, defaults.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ffrs_dds/convert.hpp"
#include "ffrs_fleet/mission_intake.hpp"
#include "ffrs_fleet/state_store.hpp"

namespace ff = ffrs::fleet;

namespace {

/// A valid mission in frame "map"; the strings point into `id`.
ffrs_msgs_msg_dds__Mission_ mission(std::string* id) {
  ffrs_msgs_msg_dds__Mission_ m{};
  m.mission_id = id->data();
  m.target = ffrs::dds::pose_stamped_now({150.0, 30.0, 0.5}, "map");
  m.water_source = ffrs::dds::pose_stamped_now({40.0, 8.0, 0.0}, "map");
  return m;
}

}  // namespace

TEST(MissionIntake, ZerosTakeTheDefaults) {
  std::string id = "m1";
  const auto in = ff::mission_request_from_msg(mission(&id), "map");
  ASSERT_TRUE(in.request) << in.reason;
  EXPECT_EQ(in.id, "m1");
  EXPECT_EQ(in.status_id, "m1");
  EXPECT_EQ(in.request->mission_id, "m1");
  const ffrs::coordinator::MissionRequest d;
  EXPECT_EQ(in.request->hose_length, ffrs::coordinator::kDefaultHoseLength);
  EXPECT_EQ(in.request->gap_min, d.gap_min);
  EXPECT_EQ(in.request->gap_max, d.gap_max);
  EXPECT_EQ(in.request->shooter_speed, d.shooter_speed);
  EXPECT_EQ(in.request->hose_speed, d.hose_speed);
  EXPECT_NEAR(in.request->target.x, 150.0, 1e-12);
  EXPECT_NEAR(in.request->target.yaw, 0.5, 1e-12);
  EXPECT_NEAR(in.request->water_source.x, 40.0, 1e-12);
  EXPECT_FALSE(in.request->water_source_has_heading);
}

TEST(MissionIntake, GivenValuesAreKept) {
  std::string id = "m2";
  auto m = mission(&id);
  m.hose_length = 120;
  m.gap_min = 5;
  m.gap_max = 12;
  m.shooter_speed = 0.5;
  m.hose_speed = 0.8;
  m.water_source_has_heading = true;
  const auto in = ff::mission_request_from_msg(m, "map");
  ASSERT_TRUE(in.request) << in.reason;
  EXPECT_EQ(in.request->hose_length, 120);
  EXPECT_EQ(in.request->gap_min, 5);
  EXPECT_EQ(in.request->gap_max, 12);
  EXPECT_EQ(in.request->shooter_speed, 0.5);
  EXPECT_EQ(in.request->hose_speed, 0.8);
  EXPECT_TRUE(in.request->water_source_has_heading);
}

TEST(MissionIntake, EmptyIdIsMission) {
  std::string id;
  const auto in = ff::mission_request_from_msg(mission(&id), "map");
  EXPECT_EQ(in.id, "mission");
  EXPECT_TRUE(in.request);
}

TEST(MissionIntake, BadIdsAreRejectedWithAShortenedId) {
  std::string id(ff::kMaxMissionIdLength + 1, 'x');
  auto in = ff::mission_request_from_msg(mission(&id), "map");
  EXPECT_FALSE(in.request);
  EXPECT_EQ(in.status_id, std::string(64, 'x') + "...");
  EXPECT_NE(in.reason.find("the limit is 256 bytes on one line"), std::string::npos) << in.reason;
  id = "two\nlines";
  in = ff::mission_request_from_msg(mission(&id), "map");
  EXPECT_FALSE(in.request);
  EXPECT_NE(in.reason.find("line breaks"), std::string::npos) << in.reason;
}

TEST(MissionIntake, BadContentIsRejected) {
  std::string id = "bad";
  auto m = mission(&id);
  m.target.pose.position.x = NAN;
  auto in = ff::mission_request_from_msg(m, "map");
  EXPECT_FALSE(in.request);
  EXPECT_NE(in.reason.find("target"), std::string::npos) << in.reason;
  EXPECT_EQ(in.status_id, "bad");

  m = mission(&id);
  m.hose_speed = -1;
  in = ff::mission_request_from_msg(m, "map");
  EXPECT_FALSE(in.request);
  EXPECT_NE(in.reason.find("hose_speed"), std::string::npos) << in.reason;

  m = mission(&id);
  m.target = ffrs::dds::pose_stamped_now({150.0, 30.0, 0.5}, "odom");
  in = ff::mission_request_from_msg(m, "map");
  EXPECT_FALSE(in.request) << "a target in another frame";
}

TEST(MissionIntake, RequestLimitsAreChecked) {
  std::string id = "gaps";
  auto m = mission(&id);
  m.gap_max = 5;  // below the default gap_min of 8 m
  auto in = ff::mission_request_from_msg(m, "map");
  ASSERT_FALSE(in.request);
  EXPECT_EQ(in.reason,
            "invalid request: the following gap limits must satisfy 0 < gap_min < gap_max (got "
            "8.0, 5.0 m)");
}

namespace {

/// A valid fire mission in frame "map" (target pose left all zeros); strings point into `id`.
ffrs_msgs_msg_dds__Mission_ fire_mission(std::string* id) {
  static std::string frame = "map";
  ffrs_msgs_msg_dds__Mission_ m{};
  m.mission_id = id->data();
  m.target.header.frame_id = frame.data();
  m.water_source = ffrs::dds::pose_stamped_now({35.0, 10.0, 0.0}, "map");
  m.has_fire = true;
  m.fire.position.x = 170.0;
  m.fire.position.y = 70.0;
  m.fire.radius = 6.0;
  m.fire.heat_release_rate = 40000.0;
  m.fire.wind_direction = -0.5;
  m.fire.wind_speed = 4.0;
  return m;
}

}  // namespace

TEST(MissionIntake, FireIsMappedIntoTheRequest) {
  std::string id = "fire1";
  const auto in = ff::mission_request_from_msg(fire_mission(&id), "map");
  ASSERT_TRUE(in.request) << in.reason;
  ASSERT_TRUE(in.request->fire);
  const ffrs::coordinator::Fire& f = *in.request->fire;
  EXPECT_EQ(f.center.x, 170.0);
  EXPECT_EQ(f.center.y, 70.0);
  EXPECT_EQ(f.radius, 6.0);
  EXPECT_EQ(f.heat_release_rate, 40000.0);
  EXPECT_EQ(f.wind_direction, -0.5);
  EXPECT_EQ(f.wind_speed, 4.0);
  EXPECT_EQ(in.request->target.x, 0.0);
  EXPECT_NEAR(in.request->water_source.x, 35.0, 1e-12);
  EXPECT_EQ(in.request->hose_length, ffrs::coordinator::kDefaultHoseLength);
}

TEST(MissionIntake, MissionWithoutFireHasNone) {
  std::string id = "m1";
  const auto in = ff::mission_request_from_msg(mission(&id), "map");
  ASSERT_TRUE(in.request) << in.reason;
  EXPECT_FALSE(in.request->fire);
}

TEST(MissionIntake, BadFiresAreRejectedWithTheReason) {
  std::string id = "badfire";
  auto m = fire_mission(&id);
  m.fire.radius = -2.0;
  auto in = ff::mission_request_from_msg(m, "map");
  EXPECT_FALSE(in.request);
  EXPECT_NE(in.reason.find("fire: radius must be finite and >= 0"), std::string::npos) << in.reason;
  m = fire_mission(&id);
  m.fire.position.x = NAN;
  in = ff::mission_request_from_msg(m, "map");
  EXPECT_FALSE(in.request);
  EXPECT_NE(in.reason.find("fire: position is not finite"), std::string::npos) << in.reason;
  // Within the message's rules, beyond the coordinator's: a 5 km fire.
  m = fire_mission(&id);
  m.fire.radius = 5000.0;
  in = ff::mission_request_from_msg(m, "map");
  EXPECT_FALSE(in.request);
  EXPECT_NE(in.reason.find("invalid fire: the radius must be in [0, 1000] m"), std::string::npos)
      << in.reason;
  m = fire_mission(&id);
  m.fire.wind_speed = 500.0;
  in = ff::mission_request_from_msg(m, "map");
  EXPECT_FALSE(in.request);
  EXPECT_NE(in.reason.find("wind speed"), std::string::npos) << in.reason;
}

TEST(MissionIntake, PairIdIsKeptAndBadOnesRejected) {
  std::string id = "m1", pair = "pair2";
  ffrs_msgs_msg_dds__Mission_ m = mission(&id);
  m.pair_id = pair.data();
  auto in = ff::mission_request_from_msg(m, "map");
  ASSERT_TRUE(in.request) << in.reason;
  EXPECT_EQ(in.pair_id, "pair2");
  m.pair_id = nullptr;  // absent: the coordinator assigns a pair
  in = ff::mission_request_from_msg(m, "map");
  ASSERT_TRUE(in.request) << in.reason;
  EXPECT_EQ(in.pair_id, "");
  std::string long_pair(65, 'p');
  m.pair_id = long_pair.data();
  in = ff::mission_request_from_msg(m, "map");
  EXPECT_FALSE(in.request);
  EXPECT_NE(in.reason.find("pair_id is 65 bytes"), std::string::npos) << in.reason;
  std::string two_lines = "a\nb";
  m.pair_id = two_lines.data();
  in = ff::mission_request_from_msg(m, "map");
  EXPECT_FALSE(in.request);
  EXPECT_NE(in.reason.find("line breaks"), std::string::npos) << in.reason;
}
