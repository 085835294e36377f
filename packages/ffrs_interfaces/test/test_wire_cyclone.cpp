// Wire format of the Cyclone DDS C types (idlc): a PoseStamped sample serialises to exactly the
// XCDR1 bytes a ROS 2 node sends, the bytes read back, and the descriptors carry ROS 2 names.
// Kept apart from the Fast DDS half: Cyclone's ddsi headers define macros (PID_PAD, ...) that
// break Fast DDS headers in the same translation unit.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "ffrs_interfaces/c/ffrs_msgs/msg/PlanRequest.h"
#include "ffrs_interfaces/c/ffrs_msgs/msg/PlanStatus.h"
#include "ffrs_interfaces/c/geometry_msgs/msg/PoseStamped.h"
#include "ffrs_interfaces/c/nav_msgs/msg/OccupancyGrid.h"
#include "ffrs_interfaces/c/nav_msgs/msg/Path.h"
#include "loopback_env.hpp"
#include "wire_bytes.hpp"

namespace {

using ffrs_test::expected_pose_stamped_bytes;
using ffrs_test::hex;
using ffrs_test::kQw;
using ffrs_test::kQz;

TEST(WireFormat, ExpectedBytesLayout) { ffrs_test::check_expected_bytes_layout(); }

// ---------------------------------------------------------------- Cyclone DDS

void fill_c_pose(geometry_msgs_msg_dds__PoseStamped_* m, char* frame) {
  std::memset(m, 0, sizeof(*m));
  m->header.stamp.sec = 1;
  m->header.stamp.nanosec = 2;
  m->header.frame_id = frame;
  m->pose.position.x = 1.5;
  m->pose.position.y = -2.0;
  m->pose.position.z = 0.0;
  m->pose.orientation.z = kQz;
  m->pose.orientation.w = kQw;
}

void expect_c_pose(const geometry_msgs_msg_dds__PoseStamped_& m) {
  EXPECT_EQ(m.header.stamp.sec, 1);
  EXPECT_EQ(m.header.stamp.nanosec, 2u);
  ASSERT_NE(m.header.frame_id, nullptr);
  EXPECT_STREQ(m.header.frame_id, "map");
  EXPECT_EQ(m.pose.position.x, 1.5);
  EXPECT_EQ(m.pose.position.y, -2.0);
  EXPECT_EQ(m.pose.position.z, 0.0);
  EXPECT_EQ(m.pose.orientation.x, 0.0);
  EXPECT_EQ(m.pose.orientation.y, 0.0);
  EXPECT_EQ(m.pose.orientation.z, kQz);
  EXPECT_EQ(m.pose.orientation.w, kQw);
}

/// Waits until `reader` has data, at most `timeout`.
bool wait_for_data(dds_entity_t participant, dds_entity_t reader, dds_duration_t timeout) {
  const dds_entity_t ws = dds_create_waitset(participant);
  const dds_entity_t rc = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(ws, rc, 0);
  const dds_return_t n = dds_waitset_wait(ws, nullptr, 0, timeout);
  dds_delete(rc);
  dds_delete(ws);
  return n > 0;
}

// Serialized bytes in Cyclone through public API: a normal writer and a reader on the same
// participant; dds_takecdr hands out the received serdata, whose CDR (encapsulation header
// included) ddsi_serdata_size / ddsi_serdata_to_ser expose. The reverse direction builds a
// serdata from the bytes (ddsi_serdata_from_ser_iov with the reader's sertype), converts it to a
// sample, and also writes it with dds_writecdr to read it back as an ordinary sample.
TEST(WireFormat, CycloneSerializesPoseStampedLikeRos2) {
  ffrs_test::require_loopback_env();
  const dds_entity_t pp = dds_create_participant(71, nullptr, nullptr);
  ASSERT_GT(pp, 0) << dds_strretcode(pp);
  const dds_entity_t tp = dds_create_topic(pp, &geometry_msgs_msg_dds__PoseStamped__desc,
                                           "ffrs_test/wire_pose", nullptr, nullptr);
  ASSERT_GT(tp, 0) << dds_strretcode(tp);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 4);
  const dds_entity_t rd = dds_create_reader(pp, tp, qos, nullptr);
  const dds_entity_t wr = dds_create_writer(pp, tp, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(rd, 0);
  ASSERT_GT(wr, 0);

  char frame[] = "map";
  geometry_msgs_msg_dds__PoseStamped_ sample;
  fill_c_pose(&sample, frame);
  ASSERT_EQ(dds_write(wr, &sample), DDS_RETCODE_OK);
  ASSERT_TRUE(wait_for_data(pp, rd, DDS_SECS(5)));

  struct ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  ASSERT_EQ(dds_takecdr(rd, &sd, 1, &info, DDS_ANY_STATE), 1);
  ASSERT_NE(sd, nullptr);
  const std::uint32_t size = ddsi_serdata_size(sd);
  std::vector<unsigned char> bytes(size);
  ddsi_serdata_to_ser(sd, 0, size, bytes.data());
  const auto expected = expected_pose_stamped_bytes();
  EXPECT_EQ(bytes, expected) << "cyclone:\n" << hex(bytes) << "\nexpected:\n" << hex(expected);

  // Deserialize the hand-made bytes.
  ddsrt_iovec_t iov;
  iov.iov_base = const_cast<unsigned char*>(expected.data());
  iov.iov_len = static_cast<decltype(iov.iov_len)>(expected.size());
  struct ddsi_serdata* from_bytes =
      ddsi_serdata_from_ser_iov(sd->type, SDK_DATA, 1, &iov, expected.size());
  ddsi_serdata_unref(sd);
  ASSERT_NE(from_bytes, nullptr);
  geometry_msgs_msg_dds__PoseStamped_ decoded;
  std::memset(&decoded, 0, sizeof(decoded));
  ASSERT_TRUE(ddsi_serdata_to_sample(from_bytes, &decoded, nullptr, nullptr));
  expect_c_pose(decoded);
  dds_sample_free(&decoded, &geometry_msgs_msg_dds__PoseStamped__desc, DDS_FREE_CONTENTS);

  // ... and through a writer: dds_writecdr consumes the reference.
  ASSERT_EQ(dds_writecdr(wr, from_bytes), DDS_RETCODE_OK);
  ASSERT_TRUE(wait_for_data(pp, rd, DDS_SECS(5)));
  void* samples[1] = {nullptr};
  ASSERT_EQ(dds_take(rd, samples, &info, 1, 1), 1);
  ASSERT_TRUE(info.valid_data);
  expect_c_pose(*static_cast<geometry_msgs_msg_dds__PoseStamped_*>(samples[0]));
  dds_return_loan(rd, samples, 1);
  dds_delete(pp);
}

TEST(TypeNames, CycloneUsesRos2Names) {
  EXPECT_STREQ(geometry_msgs_msg_dds__PoseStamped__desc.m_typename,
               "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_STREQ(nav_msgs_msg_dds__OccupancyGrid__desc.m_typename,
               "nav_msgs::msg::dds_::OccupancyGrid_");
  EXPECT_STREQ(nav_msgs_msg_dds__Path__desc.m_typename, "nav_msgs::msg::dds_::Path_");
  EXPECT_STREQ(ffrs_msgs_msg_dds__PlanRequest__desc.m_typename,
               "ffrs_msgs::msg::dds_::PlanRequest_");
  EXPECT_STREQ(ffrs_msgs_msg_dds__PlanStatus__desc.m_typename, "ffrs_msgs::msg::dds_::PlanStatus_");
}

}  // namespace
