// Interoperability smoke test: a Fast DDS writer publishes a nav_msgs OccupancyGrid on "rt/map"
// (RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1) and a Cyclone DDS reader created after the write (a
// late joiner, as a planner started after the map server) receives it unchanged.
#include <dds/dds.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <string>
#include <vector>

#include "ffrs_interfaces/c/nav_msgs/msg/OccupancyGrid.h"
#include "ffrs_interfaces/fastdds/nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "loopback_env.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;

constexpr int kDomain = 72;
constexpr std::uint32_t kWidth = 5;  // 15 cells: the int8 sequence ends unaligned
constexpr std::uint32_t kHeight = 3;

nav_msgs::msg::dds_::OccupancyGrid_ make_grid() {
  nav_msgs::msg::dds_::OccupancyGrid_ g;
  g.header().stamp().sec(1700000000);
  g.header().stamp().nanosec(123456789u);
  g.header().frame_id("map");
  g.info().map_load_time().sec(1700000000);
  g.info().map_load_time().nanosec(5u);
  g.info().resolution(0.25f);
  g.info().width(kWidth);
  g.info().height(kHeight);
  g.info().origin().position().x(-1.25);
  g.info().origin().position().y(3.5);
  g.info().origin().position().z(0.0);
  g.info().origin().orientation().w(1.0);
  std::vector<int8_t> data(kWidth * kHeight, 0);
  for (std::size_t k = 0; k < data.size(); ++k) {
    data[k] = (k % 4 == 1) ? 100 : (k == 7 ? -1 : 0);
  }
  g.data(data);
  return g;
}

TEST(Interop, FastDdsMapReachesLateCycloneReader) {
  ffrs_test::require_loopback_env();
  const auto grid = make_grid();

  // ---- Fast DDS writer (a map server)
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant =
      factory->create_participant(kDomain, fdds::PARTICIPANT_QOS_DEFAULT);
  ASSERT_NE(participant, nullptr);
  fdds::TypeSupport type(new nav_msgs::msg::dds_::OccupancyGrid_PubSubType());
  ASSERT_EQ(type.register_type(participant), ReturnCode_t::RETCODE_OK);
  fdds::Topic* topic =
      participant->create_topic("rt/map", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  ASSERT_NE(publisher, nullptr);
  fdds::DataWriterQos wqos = fdds::DATAWRITER_QOS_DEFAULT;
  wqos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wqos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  wqos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wqos.history().depth = 1;
  wqos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
  fdds::DataWriter* writer = publisher->create_datawriter(topic, wqos);
  ASSERT_NE(writer, nullptr);
  nav_msgs::msg::dds_::OccupancyGrid_ to_send = grid;
  ASSERT_TRUE(writer->write(&to_send));

  // ---- Cyclone reader, created after the write
  const auto t0 = std::chrono::steady_clock::now();
  const dds_entity_t pp = dds_create_participant(kDomain, nullptr, nullptr);
  ASSERT_GT(pp, 0) << dds_strretcode(pp);
  const dds_entity_t tp =
      dds_create_topic(pp, &nav_msgs_msg_dds__OccupancyGrid__desc, "rt/map", nullptr, nullptr);
  ASSERT_GT(tp, 0) << dds_strretcode(tp);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t rd = dds_create_reader(pp, tp, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(rd, 0) << dds_strretcode(rd);

  const dds_entity_t ws = dds_create_waitset(pp);
  const dds_entity_t rc = dds_create_readcondition(rd, DDS_ANY_STATE);
  ASSERT_EQ(dds_waitset_attach(ws, rc, 0), DDS_RETCODE_OK);
  const dds_return_t woken = dds_waitset_wait(ws, nullptr, 0, DDS_SECS(15));
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_GT(woken, 0) << "no map after " << waited << " s";
  std::printf("late-join delivery after %.3f s\n", waited);

  void* samples[1] = {nullptr};
  dds_sample_info_t info;
  ASSERT_EQ(dds_take(rd, samples, &info, 1, 1), 1);
  ASSERT_TRUE(info.valid_data);
  const auto& m = *static_cast<const nav_msgs_msg_dds__OccupancyGrid_*>(samples[0]);
  EXPECT_EQ(m.header.stamp.sec, grid.header().stamp().sec());
  EXPECT_EQ(m.header.stamp.nanosec, grid.header().stamp().nanosec());
  EXPECT_STREQ(m.header.frame_id, "map");
  EXPECT_EQ(m.info.map_load_time.sec, grid.info().map_load_time().sec());
  EXPECT_EQ(m.info.map_load_time.nanosec, grid.info().map_load_time().nanosec());
  EXPECT_EQ(m.info.resolution, 0.25f);
  EXPECT_EQ(m.info.width, kWidth);
  EXPECT_EQ(m.info.height, kHeight);
  EXPECT_EQ(m.info.origin.position.x, -1.25);
  EXPECT_EQ(m.info.origin.position.y, 3.5);
  EXPECT_EQ(m.info.origin.position.z, 0.0);
  EXPECT_EQ(m.info.origin.orientation.x, 0.0);
  EXPECT_EQ(m.info.origin.orientation.y, 0.0);
  EXPECT_EQ(m.info.origin.orientation.z, 0.0);
  EXPECT_EQ(m.info.origin.orientation.w, 1.0);
  ASSERT_EQ(m.data._length, kWidth * kHeight);
  const std::vector<int8_t> got(m.data._buffer, m.data._buffer + m.data._length);
  EXPECT_EQ(got, grid.data());
  dds_return_loan(rd, samples, 1);

  dds_delete(pp);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
}

}  // namespace
