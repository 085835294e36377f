// ffrs_map_pub: publishes a map file (ROS map_server YAML + PGM) on rt/map as a
// nav_msgs/OccupancyGrid with RELIABLE + TRANSIENT_LOCAL + KEEP_LAST 1 and stays up, so that
// planners started later still receive it.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>

#include "ffrs_dds/cli_security.hpp"
#include "ffrs_dds/convert.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_io/map_io.hpp"
#include "nav_msgs/msg/OccupancyGrid.h"

int main(int argc, char** argv) {
  CLI::App app{"ffrs_map_pub: publish a map file on rt/map (transient-local) and stay up"};
  std::string map_path, prefix, frame = "map", topic = ffrs::topics::kMap.name;
  int domain = 0;
  double exit_after = 0.0;
  app.add_option("map", map_path, "map YAML (ROS map_server format)")->required();
  ffrs::dds::SecurityConfig security;
  ffrs::dds::add_participant_options(app, &domain, &prefix, &security,
                                     "topic prefix after rt/ (test isolation)");
  app.add_option("--topic", topic, "topic name after rt/<prefix>");
  app.add_option("--frame", frame, "frame_id of the map");
  app.add_option("--exit-after", exit_after, "exit after this many seconds (0: until a signal)");
  CLI11_PARSE(app, argc, argv);
  std::string err;
  auto grid = ffrs::io::load_map_yaml(map_path, &err);
  if (!grid) {
    std::fprintf(stderr, "ffrs_map_pub: %s\n", err.c_str());
    return 2;
  }
  ffrs::dds::warn_if_no_config("ffrs_map_pub");
  try {
    ffrs::dds::Participant p(static_cast<dds_domainid_t>(domain), security);
    const dds_entity_t w =
        p.writer(&nav_msgs_msg_dds__OccupancyGrid__desc, ffrs::dds::ros_topic(prefix, topic),
                 ffrs::topics::kMap.profile);
    std::vector<std::int8_t> storage;
    nav_msgs_msg_dds__OccupancyGrid_ msg;
    ffrs::dds::grid_to_msg(*grid, frame, &storage, &msg);
    ffrs::dds::now(&msg.header.stamp.sec, &msg.header.stamp.nanosec);
    msg.info.map_load_time = msg.header.stamp;
    ffrs::dds::check(dds_write(w, &msg), "dds_write map");
    std::printf("ffrs_map_pub: published %s: %d x %d cells at %.3f m on %s\n", map_path.c_str(),
                grid->width(), grid->height(), grid->resolution(),
                ffrs::dds::ros_topic(prefix, topic).c_str());
    std::fflush(stdout);
    ffrs::dds::wait_for_stop(p.get(), exit_after);
    return 0;
  } catch (const ffrs::dds::DdsError& e) {
    std::fprintf(stderr, "ffrs_map_pub: DDS error: %s\n", e.what());
    return 1;
  }
}
