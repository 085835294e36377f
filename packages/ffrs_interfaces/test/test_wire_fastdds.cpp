// Wire format of the Fast DDS C++ types (fastddsgen): a PoseStamped serialises to exactly the
// XCDR1 bytes a ROS 2 node sends, the bytes read back, and the PubSubTypes carry ROS 2 names.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "ffrs_msgs/msg/PlanRequestPubSubTypes.h"
#include "ffrs_msgs/msg/PlanStatusPubSubTypes.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "nav_msgs/msg/PathPubSubTypes.h"
#include "wire_bytes.hpp"

namespace {

using ffrs_test::expected_pose_stamped_bytes;
using ffrs_test::hex;
using ffrs_test::kQw;
using ffrs_test::kQz;

// ---------------------------------------------------------------- Fast DDS

TEST(WireFormat, FastDdsSerializesPoseStampedLikeRos2) {
  geometry_msgs::msg::dds_::PoseStamped_ msg;
  msg.header().stamp().sec(1);
  msg.header().stamp().nanosec(2);
  msg.header().frame_id("map");
  msg.pose().position().x(1.5);
  msg.pose().position().y(-2.0);
  msg.pose().position().z(0.0);
  msg.pose().orientation().x(0.0);
  msg.pose().orientation().y(0.0);
  msg.pose().orientation().z(kQz);
  msg.pose().orientation().w(kQw);

  geometry_msgs::msg::dds_::PoseStamped_PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  ASSERT_TRUE(type.serialize(&msg, &payload));
  const std::vector<unsigned char> bytes(payload.data, payload.data + payload.length);
  const auto expected = expected_pose_stamped_bytes();
  EXPECT_EQ(bytes, expected) << "fast dds:\n" << hex(bytes) << "\nexpected:\n" << hex(expected);

  eprosima::fastrtps::rtps::SerializedPayload_t in(static_cast<std::uint32_t>(expected.size()));
  std::memcpy(in.data, expected.data(), expected.size());
  in.length = static_cast<std::uint32_t>(expected.size());
  geometry_msgs::msg::dds_::PoseStamped_ out;
  ASSERT_TRUE(type.deserialize(&in, &out));
  EXPECT_EQ(out.header().stamp().sec(), 1);
  EXPECT_EQ(out.header().stamp().nanosec(), 2u);
  EXPECT_EQ(out.header().frame_id(), "map");
  EXPECT_EQ(out.pose().position().x(), 1.5);
  EXPECT_EQ(out.pose().position().y(), -2.0);
  EXPECT_EQ(out.pose().position().z(), 0.0);
  EXPECT_EQ(out.pose().orientation().x(), 0.0);
  EXPECT_EQ(out.pose().orientation().y(), 0.0);
  EXPECT_EQ(out.pose().orientation().z(), kQz);
  EXPECT_EQ(out.pose().orientation().w(), kQw);
  EXPECT_TRUE(out == msg);
}

TEST(TypeNames, FastDdsUsesRos2Names) {
  EXPECT_EQ(std::string(geometry_msgs::msg::dds_::PoseStamped_PubSubType().getName()),
            "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_EQ(std::string(nav_msgs::msg::dds_::OccupancyGrid_PubSubType().getName()),
            "nav_msgs::msg::dds_::OccupancyGrid_");
  EXPECT_EQ(std::string(nav_msgs::msg::dds_::Path_PubSubType().getName()),
            "nav_msgs::msg::dds_::Path_");
  EXPECT_EQ(std::string(ffrs_msgs::msg::dds_::PlanRequest_PubSubType().getName()),
            "ffrs_msgs::msg::dds_::PlanRequest_");
  EXPECT_EQ(std::string(ffrs_msgs::msg::dds_::PlanStatus_PubSubType().getName()),
            "ffrs_msgs::msg::dds_::PlanStatus_");
}

}  // namespace
