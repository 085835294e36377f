// ffrs_bridge: a Foxglove WebSocket protocol server (subprotocol foxglove.websocket.v1) that
// joins the DDS domain as an ordinary Cyclone DDS participant. Every topic of the ffrs topic
// table is advertised as a channel with message encoding "cdr" and its ROS 2 definition
// (schema encoding "ros2msg"); the samples' serialized CDR (with the 4-byte encapsulation
// header) is forwarded as received. From the zones, mission statuses, routes, plans and robot
// poses it reads, the bridge publishes visualization_msgs/MarkerArray on rt/<prefix>markers and
// a static map frame (tf2_msgs/TFMessage) on rt/<prefix>tf_static, which it forwards like any
// other topic. With --allow-publish the server offers clientPublish: a client may publish
// geometry_msgs/msg/PoseStamped on /goal_pose (written to the planner's goal topic),
// PoseStamped or PoseWithCovarianceStamped on /initialpose (written as the robot's pose) and
// geometry_msgs/msg/PointStamped on /clicked_point (a fire: written as a fire mission to the
// coordinator). With DDS Security, --allow-publish needs an identity permitted to command.
// Bad client input gets a status message (or, for a message over 1 MiB, a closed connection);
// nothing a client sends stops the server.
//
// Threads: the WebSocket server runs on one asio thread, which owns every client's state; a DDS
// thread waits on the readers, takes the serialized samples, posts them to the asio thread and
// keeps the scene that the markers are drawn from.
#include <dds/ddsi/ddsi_serdata.h>

#include <CLI/CLI.hpp>
#include <asio.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "ffrs_bridge/cdr.hpp"
#include "ffrs_bridge/markers.hpp"
#include "ffrs_bridge/protocol.hpp"
#include "ffrs_bridge/schemas.hpp"
#include "ffrs_dds/cli_security.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_interfaces/topics.hpp"
#include "ffrs_msgs/msg/HazardZones.h"
#include "ffrs_msgs/msg/Mission.h"
#include "ffrs_msgs/msg/MissionStatus.h"
#include "ffrs_msgs/msg/PlanRequest.h"
#include "ffrs_msgs/msg/PlanStatus.h"
#include "ffrs_msgs/msg/Schedule.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Path.h"
#include "tf2_msgs/msg/TFMessage.h"
#include "visualization_msgs/msg/MarkerArray.h"

namespace {

constexpr const char* kClickedPoint = "clicked_point";

using Server = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
using ffrs::bridge::StatusLevel;

/// Samples of a transient-local topic kept for clients that subscribe later.
constexpr std::size_t kMaxCached = 16;

const dds_topic_descriptor_t* descriptor(const std::string& dds_type) {
  static const std::map<std::string, const dds_topic_descriptor_t*> table = {
      {"nav_msgs::msg::dds_::OccupancyGrid_", &nav_msgs_msg_dds__OccupancyGrid__desc},
      {"nav_msgs::msg::dds_::Path_", &nav_msgs_msg_dds__Path__desc},
      {"geometry_msgs::msg::dds_::PoseStamped_", &geometry_msgs_msg_dds__PoseStamped__desc},
      {"geometry_msgs::msg::dds_::PoseWithCovarianceStamped_",
       &geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc},
      {"ffrs_msgs::msg::dds_::PlanRequest_", &ffrs_msgs_msg_dds__PlanRequest__desc},
      {"ffrs_msgs::msg::dds_::PlanStatus_", &ffrs_msgs_msg_dds__PlanStatus__desc},
      {"ffrs_msgs::msg::dds_::HazardZones_", &ffrs_msgs_msg_dds__HazardZones__desc},
      {"ffrs_msgs::msg::dds_::Mission_", &ffrs_msgs_msg_dds__Mission__desc},
      {"ffrs_msgs::msg::dds_::MissionStatus_", &ffrs_msgs_msg_dds__MissionStatus__desc},
      {"ffrs_msgs::msg::dds_::Schedule_", &ffrs_msgs_msg_dds__Schedule__desc},
      {"visualization_msgs::msg::dds_::MarkerArray_",
       &visualization_msgs_msg_dds__MarkerArray__desc},
      {"tf2_msgs::msg::dds_::TFMessage_", &tf2_msgs_msg_dds__TFMessage__desc},
  };
  const auto it = table.find(dds_type);
  return it == table.end() ? nullptr : it->second;
}

uint64_t now_ns() {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count());
}

struct Sample {
  std::shared_ptr<const std::string> payload;  // serialized CDR with its encapsulation header
  uint64_t time_ns = 0;
};

/// What a channel's samples tell the marker scene.
enum class Role {
  kNone,
  kZones,
  kMissionStatus,
  kPlan,
  kShooterRoute,
  kHoseRoute,
  kRollbackRoute,
  kLaidHose,
  kShooterPose,
  kHosePose
};

Role role_of(const ffrs::topics::Topic& t) {
  namespace tp = ffrs::topics;
  const std::pair<const tp::Topic*, Role> roles[] = {
      {&tp::kHazardZones, Role::kZones},  {&tp::kMissionStatus, Role::kMissionStatus},
      {&tp::kPlan, Role::kPlan},          {&tp::kShooterPlan, Role::kShooterRoute},
      {&tp::kHosePlan, Role::kHoseRoute}, {&tp::kRollbackPlan, Role::kRollbackRoute},
      {&tp::kLaidHose, Role::kLaidHose},  {&tp::kShooterPose, Role::kShooterPose},
      {&tp::kHosePose, Role::kHosePose}};
  for (const auto& [topic, role] : roles)
    if (std::string(topic->name) == t.name) return role;
  return Role::kNone;
}

struct Channel {
  ffrs::bridge::ServerChannel info;
  const dds_topic_descriptor_t* desc = nullptr;
  Role role = Role::kNone;
  dds_entity_t reader = 0;
  std::size_t cache_depth = 0;
  std::deque<Sample> cache;  // asio thread only
};

/// What a client channel publishes to.
enum class Sink { kGoal, kInitialPose, kFire };

struct ClientChannel {
  Sink sink;
  bool with_covariance = false;  // PoseWithCovarianceStamped rather than PoseStamped
  std::string topic;
};

struct Client {
  std::map<uint32_t, std::size_t> subscriptions;  // subscription id -> channel index
  std::map<uint32_t, ClientChannel> channels;     // client channel id -> sink
  uint64_t dropped = 0;
  bool slow_reported = false;
};

struct Options {
  int domain = 0;
  std::string prefix;
  std::string address = "127.0.0.1";
  int port = 8765;
  bool allow_publish = false;
  std::string name = "ffrs_bridge";
  ffrs::dds::SecurityConfig security;
  bool markers = true;
  ffrs::bridge::MarkerStyle style;
  double marker_period = 0.2;  // [s] shortest time between two marker arrays
  // Fires from /clicked_point.
  double fire_radius = 5.0;  // [m]
  bool has_water_source = false;
  double water_source[3] = {0, 0, 0};  // x, y [m], heading [rad]
  bool water_source_has_heading = false;
  std::string shooter_id = "shooter", hose_id = "hose";
  double hose_length = 0;  // [m], 0: the coordinator's 300 m
  // Bytes queued for one client beyond which its messages are dropped (a slow client).
  std::size_t max_buffered = 16u << 20;
};

double yaw_of(const geometry_msgs_msg_dds__Quaternion_& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

std::vector<ffrs::bridge::Pose2> path_poses(const nav_msgs_msg_dds__Path_& p) {
  std::vector<ffrs::bridge::Pose2> out;
  for (uint32_t i = 0; i < p.poses._length; ++i) {
    const auto& ps = p.poses._buffer[i].pose;
    out.push_back({ps.position.x, ps.position.y, yaw_of(ps.orientation)});
  }
  return out;
}

class Bridge {
 public:
  explicit Bridge(const Options& o)
      : opt_(o), participant_(static_cast<dds_domainid_t>(o.domain), o.security) {
    for (const auto& t : ffrs::topics::kAll) {
      const dds_topic_descriptor_t* desc = descriptor(t.dds_type);
      std::string err;
      auto schema = ffrs::bridge::ros2msg_schema(t.ros_type, &err);
      if (!desc || !schema) throw std::runtime_error("topic " + std::string(t.name) + ": " + err);
      auto ch = std::make_unique<Channel>();
      // Channel ids are 1 + the index in channels_.
      const auto id = static_cast<uint32_t>(channels_.size() + 1);
      ch->info = {id, "/" + o.prefix + t.name, "cdr", t.ros_type, *schema, "ros2msg"};
      ch->desc = desc;
      ch->role = role_of(t);
      const auto spec = ffrs::dds::default_qos(t.profile);
      ch->cache_depth = spec.transient_local ? std::min<std::size_t>(spec.depth, kMaxCached) : 0;
      try {
        ch->reader = participant_.reader(desc, ffrs::dds::ros_topic(o.prefix, t.name),
                                         ffrs::topics::reader_qos(spec));
      } catch (const ffrs::dds::DdsError& e) {
        // An identity whose permissions do not let it read a topic: that channel is not
        // offered, the others are.
        if (!o.security.enabled()) throw;
        std::fprintf(stderr, "ffrs_bridge: warning: channel %s not offered: %s\n",
                     ch->info.topic.c_str(), e.what());
        continue;
      }
      channels_.push_back(std::move(ch));
    }
    if (o.allow_publish) create_command_writers();
    if (o.markers) create_marker_writers();
    guard_ = ffrs::dds::check(dds_create_guardcondition(participant_.get()), "guard condition");
    waitset_ = ffrs::dds::check(dds_create_waitset(participant_.get()), "waitset");
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      ffrs::dds::check(dds_set_status_mask(channels_[i]->reader, DDS_DATA_AVAILABLE_STATUS),
                       "status mask");
      ffrs::dds::check(
          dds_waitset_attach(waitset_, channels_[i]->reader, static_cast<dds_attach_t>(i)),
          "waitset attach");
    }
    ffrs::dds::check(dds_waitset_attach(waitset_, guard_, -1), "waitset attach");

    server_.clear_access_channels(websocketpp::log::alevel::all);
    server_.clear_error_channels(websocketpp::log::elevel::all);
    server_.init_asio(&io_);
    server_.set_reuse_addr(true);
    // Messages go out as soon as they are written (no Nagle delay behind an unacknowledged one).
    server_.set_tcp_post_init_handler([this](Hdl h) {
      std::error_code ec;
      auto con = server_.get_con_from_hdl(h, ec);
      if (!ec) con->get_raw_socket().set_option(asio::ip::tcp::no_delay(true), ec);
    });
    server_.set_max_message_size(ffrs::bridge::kMaxClientMessage);
    server_.set_validate_handler([this](Hdl h) { return validate(h); });
    server_.set_open_handler([this](Hdl h) { on_open(h); });
    server_.set_close_handler([this](Hdl h) { on_close(h); });
    server_.set_fail_handler([this](Hdl h) { clients_.erase(h); });
    server_.set_message_handler([this](Hdl h, Server::message_ptr m) { on_message(h, m); });
  }

  /// The writers of what clients may publish. With DDS Security, an identity that may not
  /// command (publish goals, robot poses and missions) cannot enable publishing.
  void create_command_writers() {
    namespace tp = ffrs::topics;
    const char* topic = "";
    try {
      topic = tp::kGoalPose.name;
      goal_writer_ =
          participant_.writer(&geometry_msgs_msg_dds__PoseStamped__desc,
                              ffrs::dds::ros_topic(opt_.prefix, topic), tp::kGoalPose.profile);
      topic = tp::kInitialPose.name;
      pose_writer_ =
          participant_.writer(&geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc,
                              ffrs::dds::ros_topic(opt_.prefix, topic), tp::kInitialPose.profile);
      topic = tp::kMission.name;
      mission_writer_ =
          participant_.writer(&ffrs_msgs_msg_dds__Mission__desc,
                              ffrs::dds::ros_topic(opt_.prefix, topic), tp::kMission.profile);
    } catch (const ffrs::dds::DdsError& e) {
      if (!opt_.security.enabled()) throw;
      throw std::runtime_error(
          "client publishing (allow-publish) refused: DDS Security identity '" +
          opt_.security.identity + "' is not permitted to command (its writer of rt/" +
          opt_.prefix + topic + " was refused: " + e.what() +
          "); start the bridge without allow-publish, or with an identity whose permissions "
          "grant goal_pose, initialpose and ffrs/mission (hq)");
    }
  }

  /// The writers of the markers and the static map frame; without them (an identity not
  /// permitted to publish them) the bridge runs without markers.
  void create_marker_writers() {
    namespace tp = ffrs::topics;
    try {
      markers_writer_ = participant_.writer(&visualization_msgs_msg_dds__MarkerArray__desc,
                                            ffrs::dds::ros_topic(opt_.prefix, tp::kMarkers.name),
                                            tp::kMarkers.profile);
      tf_writer_ = participant_.writer(&tf2_msgs_msg_dds__TFMessage__desc,
                                       ffrs::dds::ros_topic(opt_.prefix, tp::kTfStatic.name),
                                       tp::kTfStatic.profile);
    } catch (const ffrs::dds::DdsError& e) {
      std::fprintf(stderr, "ffrs_bridge: warning: no markers and no map frame: %s\n", e.what());
      markers_writer_ = tf_writer_ = 0;
    }
  }

  int run() {
    std::error_code ec;
    asio::ip::address addr = asio::ip::make_address(opt_.address, ec);
    if (ec) {
      std::fprintf(stderr, "ffrs_bridge: bad --address '%s': %s\n", opt_.address.c_str(),
                   ec.message().c_str());
      return 2;
    }
    if (!addr.is_loopback())
      std::fprintf(stderr, "ffrs_bridge: warning: listening on %s, reachable from other machines\n",
                   opt_.address.c_str());
    server_.listen(asio::ip::tcp::endpoint(addr, static_cast<unsigned short>(opt_.port)), ec);
    if (!ec) server_.start_accept(ec);
    if (ec) {
      std::fprintf(stderr, "ffrs_bridge: cannot listen on %s:%d: %s\n", opt_.address.c_str(),
                   opt_.port, ec.message().c_str());
      return 1;
    }
    asio::signal_set signals(io_, SIGINT, SIGTERM);
    signals.async_wait([this](const std::error_code& e, int) {
      if (!e) shutdown();
    });
    if (tf_writer_) write_tf_static();
    std::thread dds([this] { dds_loop(); });
    std::printf(
        "ffrs_bridge: listening on ws://%s:%d (%s), domain %d, %zu channels, client "
        "publishing %s\n",
        opt_.address.c_str(), opt_.port, ffrs::bridge::kSubprotocol, opt_.domain, channels_.size(),
        opt_.allow_publish ? "allowed" : "off");
    std::fflush(stdout);
    io_.run();
    stop_ = true;
    dds_set_guardcondition(guard_, true);
    dds.join();
    std::printf("ffrs_bridge: stopped\n");
    return 0;
  }

 private:
  // ---- DDS thread ------------------------------------------------------------------------
  void dds_loop() {
    using Clock = std::chrono::steady_clock;
    std::vector<dds_attach_t> triggered(channels_.size() + 1);
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(opt_.marker_period));
    Clock::time_point last_markers = Clock::now() - period;
    while (!stop_) {
      dds_duration_t timeout = DDS_MSECS(500);
      if (scene_dirty_) {
        const auto due = last_markers + period - Clock::now();
        timeout = std::max<dds_duration_t>(
            0, std::chrono::duration_cast<std::chrono::nanoseconds>(due).count());
      }
      const dds_return_t n =
          dds_waitset_wait(waitset_, triggered.data(), triggered.size(), timeout);
      if (n < 0) {
        std::fprintf(stderr, "ffrs_bridge: waitset: %s\n", dds_strretcode(n));
        break;
      }
      for (dds_return_t i = 0; i < n && !stop_; ++i)
        if (triggered[i] >= 0) take(static_cast<std::size_t>(triggered[i]));
      if (scene_dirty_ && Clock::now() >= last_markers + period) {
        write_markers();
        scene_dirty_ = false;
        last_markers = Clock::now();
      }
    }
  }

  void take(std::size_t index) {
    constexpr uint32_t kBatch = 16;
    struct ddsi_serdata* buf[kBatch];
    dds_sample_info_t infos[kBatch];
    while (true) {
      const dds_return_t n =
          dds_takecdr(channels_[index]->reader, buf, kBatch, infos, DDS_ANY_STATE);
      if (n <= 0) return;
      const uint64_t t = now_ns();
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          const uint32_t size = ddsi_serdata_size(buf[i]);
          auto bytes = std::make_shared<std::string>(size, '\0');
          ddsi_serdata_to_ser(buf[i], 0, size, bytes->data());
          asio::post(io_, [this, index, s = Sample{std::move(bytes), t}] { deliver(index, s); });
          if (markers_writer_ && channels_[index]->role != Role::kNone)
            update_scene(*channels_[index], buf[i]);
        }
        ddsi_serdata_unref(buf[i]);
      }
      if (static_cast<uint32_t>(n) < kBatch) return;
    }
  }

  /// Decodes one sample of a scene topic into the scene (DDS thread).
  void update_scene(const Channel& ch, const struct ddsi_serdata* sd) {
    using namespace ffrs::bridge;
    std::unique_ptr<void, std::function<void(void*)>> sample(
        dds_alloc(ch.desc->m_size), [&ch](void* p) { dds_sample_free(p, ch.desc, DDS_FREE_ALL); });
    std::memset(sample.get(), 0, ch.desc->m_size);
    if (!ddsi_serdata_to_sample(sd, sample.get(), nullptr, nullptr)) {
      std::fprintf(stderr, "ffrs_bridge: a sample on %s does not deserialize\n",
                   ch.info.topic.c_str());
      return;
    }
    Scene& sc = scene_;
    switch (ch.role) {
      case Role::kNone:
        return;
      case Role::kZones: {
        const auto& m = *static_cast<const ffrs_msgs_msg_dds__HazardZones_*>(sample.get());
        sc.zones.clear();
        for (uint32_t i = 0; i < m.zones._length; ++i) {
          const auto& z = m.zones._buffer[i];
          ZoneShape shape;
          shape.id = z.id ? z.id : "";
          shape.circle = z.kind == 0;
          shape.center = {z.center.x, z.center.y, 0};
          shape.radius = z.radius;
          for (uint32_t k = 0; k < z.polygon._length; ++k)
            shape.polygon.push_back({z.polygon._buffer[k].x, z.polygon._buffer[k].y, 0});
          sc.zones.push_back(std::move(shape));
        }
        break;
      }
      case Role::kMissionStatus: {
        const auto& m = *static_cast<const ffrs_msgs_msg_dds__MissionStatus_*>(sample.get());
        // MissionStatus.state: 2 planned (0 accepted, 1 planning, 3 rejected, 4 superseded).
        // The fire and the shooting pose drawn are those of the planned routes: the other
        // statuses (a mission still planning, one rejected) leave the scene as it is.
        constexpr uint8_t kPlanned = 2;
        if (m.state != kPlanned) return;
        sc.mission_id = m.mission_id ? m.mission_id : "";
        sc.fire.reset();
        sc.shooting_pose.reset();
        if (m.has_fire)
          sc.fire = FireShape{{m.fire.position.x, m.fire.position.y, 0},
                              m.fire.radius,
                              m.robot_zone_radius,
                              m.hose_zone_radius};
        if (m.has_shooting_pose)
          sc.shooting_pose = Pose2{m.shooting_pose.position.x, m.shooting_pose.position.y,
                                   yaw_of(m.shooting_pose.orientation)};
        break;
      }
      case Role::kPlan:
        sc.plan = path_poses(*static_cast<const nav_msgs_msg_dds__Path_*>(sample.get()));
        break;
      case Role::kShooterRoute:
        sc.shooter_route = path_poses(*static_cast<const nav_msgs_msg_dds__Path_*>(sample.get()));
        break;
      case Role::kHoseRoute:
        sc.hose_route = path_poses(*static_cast<const nav_msgs_msg_dds__Path_*>(sample.get()));
        break;
      case Role::kRollbackRoute:
        sc.rollback_route = path_poses(*static_cast<const nav_msgs_msg_dds__Path_*>(sample.get()));
        break;
      case Role::kLaidHose: {
        sc.laid_hose.clear();
        for (const Pose2& p :
             path_poses(*static_cast<const nav_msgs_msg_dds__Path_*>(sample.get())))
          sc.laid_hose.push_back({p.x, p.y, 0});
        break;
      }
      case Role::kShooterPose:
      case Role::kHosePose: {
        const auto& m = *static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(sample.get());
        const Pose2 p{m.pose.position.x, m.pose.position.y, yaw_of(m.pose.orientation)};
        (ch.role == Role::kShooterPose ? sc.shooter_pose : sc.hose_pose) = p;
        break;
      }
    }
    scene_dirty_ = true;
  }

  /// Writes the scene's markers (DDS thread).
  void write_markers() {
    using namespace ffrs::bridge;
    const std::vector<MarkerSpec> specs = scene_markers(scene_, opt_.style);
    std::vector<visualization_msgs_msg_dds__Marker_> ms(specs.size());
    std::vector<std::vector<geometry_msgs_msg_dds__Point_>> points(specs.size());
    static char kEmpty[] = "";
    std::string frame = "map";
    builtin_interfaces_msg_dds__Time_ stamp{};
    ffrs::dds::now(&stamp.sec, &stamp.nanosec);
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const MarkerSpec& s = specs[i];
      visualization_msgs_msg_dds__Marker_& m = ms[i];
      m.header.stamp = stamp;
      m.header.frame_id = frame.data();
      m.ns = const_cast<char*>(s.ns.c_str());
      m.id = s.id;
      m.type = s.type;
      m.action = s.action;
      m.pose.position = {s.position.x, s.position.y, s.position.z};
      m.pose.orientation = {s.orientation[0], s.orientation[1], s.orientation[2], s.orientation[3]};
      m.scale = {s.scale.x, s.scale.y, s.scale.z};
      m.color = {s.color.r, s.color.g, s.color.b, s.color.a};
      for (const P3& p : s.points) points[i].push_back({p.x, p.y, p.z});
      m.points._buffer = points[i].data();
      m.points._length = m.points._maximum = static_cast<uint32_t>(points[i].size());
      m.points._release = false;
      m.texture_resource = kEmpty;
      m.texture.header.frame_id = kEmpty;
      m.texture.format = kEmpty;
      m.text = const_cast<char*>(s.text.c_str());
      m.mesh_resource = kEmpty;
      m.mesh_file.filename = kEmpty;
    }
    visualization_msgs_msg_dds__MarkerArray_ arr{};
    arr.markers._buffer = ms.data();
    arr.markers._length = arr.markers._maximum = static_cast<uint32_t>(ms.size());
    arr.markers._release = false;
    const dds_return_t rc = dds_write(markers_writer_, &arr);
    if (rc < 0) std::fprintf(stderr, "ffrs_bridge: markers not written: %s\n", dds_strretcode(rc));
  }

  /// The static map frame: map -> odom, identity (what a 3D view needs to draw the map frame).
  void write_tf_static() {
    geometry_msgs_msg_dds__TransformStamped_ t{};
    ffrs::dds::now(&t.header.stamp.sec, &t.header.stamp.nanosec);
    static char kMap[] = "map";
    static char kOdom[] = "odom";
    t.header.frame_id = kMap;
    t.child_frame_id = kOdom;
    t.transform.rotation.w = 1.0;
    tf2_msgs_msg_dds__TFMessage_ m{};
    m.transforms._buffer = &t;
    m.transforms._length = m.transforms._maximum = 1;
    m.transforms._release = false;
    const dds_return_t rc = dds_write(tf_writer_, &m);
    if (rc < 0)
      std::fprintf(stderr, "ffrs_bridge: map frame not written: %s\n", dds_strretcode(rc));
  }

  // ---- asio thread -----------------------------------------------------------------------
  bool validate(Hdl h) {
    auto con = server_.get_con_from_hdl(h);
    for (const std::string& p : con->get_requested_subprotocols())
      if (p == ffrs::bridge::kSubprotocol) {
        con->select_subprotocol(p);
        return true;
      }
    std::printf("ffrs_bridge: refused a client without subprotocol %s\n",
                ffrs::bridge::kSubprotocol);
    std::fflush(stdout);
    return false;
  }

  void on_open(Hdl h) {
    clients_[h];
    send_text(h, ffrs::bridge::server_info_json(opt_.name, opt_.allow_publish, session_));
    std::vector<ffrs::bridge::ServerChannel> list;
    for (const auto& c : channels_) list.push_back(c->info);
    send_text(h, ffrs::bridge::advertise_json(list));
    std::printf("ffrs_bridge: client connected (%zu connected)\n", clients_.size());
    std::fflush(stdout);
  }

  void on_close(Hdl h) {
    clients_.erase(h);
    std::printf("ffrs_bridge: client disconnected (%zu connected)\n", clients_.size());
    std::fflush(stdout);
  }

  void status(Hdl h, StatusLevel level, const std::string& msg) {
    send_text(h, ffrs::bridge::status_json(level, msg));
  }

  void send_text(Hdl h, const std::string& text) {
    std::error_code ec;
    server_.send(h, text, websocketpp::frame::opcode::text, ec);
  }

  void send_sample(Hdl h, Client& c, uint32_t sub, const Sample& s) {
    std::error_code ec;
    auto con = server_.get_con_from_hdl(h, ec);
    if (ec) return;
    if (con->get_buffered_amount() > opt_.max_buffered) {
      ++c.dropped;
      if (!c.slow_reported) {
        c.slow_reported = true;
        const std::string mib = std::to_string(opt_.max_buffered >> 20);
        status(h, StatusLevel::kWarning,
               "the client reads too slowly: messages are dropped while more than " + mib +
                   " MiB wait");
        std::printf(
            "ffrs_bridge: a client reads too slowly (%s MiB waiting): its messages are "
            "dropped until it catches up\n",
            mib.c_str());
        std::fflush(stdout);
      }
      return;
    }
    if (c.slow_reported) {
      std::printf("ffrs_bridge: a slow client caught up (%llu messages dropped)\n",
                  static_cast<unsigned long long>(c.dropped));
      std::fflush(stdout);
    }
    c.slow_reported = false;
    const auto& p = *s.payload;
    const std::string frame = ffrs::bridge::message_data_frame(
        sub, s.time_ns, reinterpret_cast<const uint8_t*>(p.data()), p.size());
    server_.send(h, frame, websocketpp::frame::opcode::binary, ec);
  }

  void deliver(std::size_t index, const Sample& s) {
    Channel& ch = *channels_[index];
    if (ch.cache_depth) {
      ch.cache.push_back(s);
      while (ch.cache.size() > ch.cache_depth) ch.cache.pop_front();
    }
    for (auto& [h, c] : clients_)
      for (const auto& [sub, chan] : c.subscriptions)
        if (chan == index) send_sample(h, c, sub, s);
  }

  void on_message(Hdl h, const Server::message_ptr& m) {
    auto it = clients_.find(h);
    if (it == clients_.end()) return;
    try {
      const std::string& payload = m->get_payload();
      if (m->get_opcode() == websocketpp::frame::opcode::text)
        on_text(h, it->second, payload);
      else
        on_binary(h, it->second, reinterpret_cast<const uint8_t*>(payload.data()), payload.size());
    } catch (const std::exception& e) {
      status(h, StatusLevel::kError, std::string("internal error: ") + e.what());
    }
  }

  void on_text(Hdl h, Client& c, const std::string& text) {
    using namespace ffrs::bridge;
    const TextMessage msg = parse_text(text);
    if (const auto* e = std::get_if<ParseError>(&msg)) {
      status(h, StatusLevel::kError, "bad message: " + e->reason);
    } else if (const auto* u = std::get_if<Unsupported>(&msg)) {
      status(h, StatusLevel::kError, "'" + u->op + "' is not offered by this server");
    } else if (const auto* s = std::get_if<Subscribe>(&msg)) {
      for (const auto& [sub, chan] : s->subscriptions) subscribe(h, c, sub, chan);
    } else if (const auto* u = std::get_if<Unsubscribe>(&msg)) {
      for (uint32_t sub : u->subscription_ids)
        if (!c.subscriptions.erase(sub))
          status(h, StatusLevel::kError, "unsubscribe: no subscription " + std::to_string(sub));
    } else if (const auto* a = std::get_if<ClientAdvertise>(&msg)) {
      for (const auto& ch : a->channels) advertise(h, c, ch);
    } else if (const auto* u = std::get_if<ClientUnadvertise>(&msg)) {
      for (uint32_t id : u->channel_ids)
        if (!c.channels.erase(id))
          status(h, StatusLevel::kError, "unadvertise: no client channel " + std::to_string(id));
    }
  }

  void subscribe(Hdl h, Client& c, uint32_t sub, uint32_t chan) {
    if (chan == 0 || chan > channels_.size()) {
      status(h, StatusLevel::kError,
             "subscribe: no channel " + std::to_string(chan) + " (subscription " +
                 std::to_string(sub) + " ignored)");
      return;
    }
    const std::size_t index = chan - 1;
    if (c.subscriptions.count(sub)) {
      status(h, StatusLevel::kError,
             "subscribe: subscription id " + std::to_string(sub) + " is in use");
      return;
    }
    for (const auto& [other, i] : c.subscriptions)
      if (i == index) {
        status(h, StatusLevel::kError,
               "subscribe: channel " + std::to_string(chan) + " is already subscribed (id " +
                   std::to_string(other) + ")");
        return;
      }
    c.subscriptions[sub] = index;
    for (const Sample& s : channels_[index]->cache) send_sample(h, c, sub, s);
  }

  bool topic_is(const std::string& topic, const char* name) const {
    return topic == std::string("/") + name || topic == "/" + opt_.prefix + name;
  }

  void advertise(Hdl h, Client& c, const ffrs::bridge::ClientChannel& ch) {
    if (!opt_.allow_publish) {
      status(h, StatusLevel::kError,
             "advertise: client publishing is off on this server (no clientPublish; start "
             "ffrs_bridge with --allow-publish)");
      return;
    }
    if (ch.encoding != "cdr") {
      status(h, StatusLevel::kError,
             "advertise: channel " + std::to_string(ch.id) + " encoding '" + ch.encoding +
                 "' is not supported (cdr)");
      return;
    }
    const bool pose = ch.schema_name == "geometry_msgs/msg/PoseStamped";
    const bool cov = ch.schema_name == "geometry_msgs/msg/PoseWithCovarianceStamped";
    const bool point = ch.schema_name == "geometry_msgs/msg/PointStamped";
    ClientChannel out{};
    out.topic = ch.topic;
    if (topic_is(ch.topic, ffrs::topics::kGoalPose.name) && pose) {
      out.sink = Sink::kGoal;
    } else if (topic_is(ch.topic, ffrs::topics::kInitialPose.name) && (pose || cov)) {
      out.sink = Sink::kInitialPose;
      out.with_covariance = cov;
    } else if (topic_is(ch.topic, kClickedPoint) && point) {
      if (!opt_.has_water_source) {
        status(h, StatusLevel::kError,
               "advertise: channel " + std::to_string(ch.id) +
                   " '/clicked_point': fires need a water source for the hose (start "
                   "ffrs_bridge with --water-source X,Y)");
        return;
      }
      out.sink = Sink::kFire;
    } else {
      status(h, StatusLevel::kError,
             "advertise: channel " + std::to_string(ch.id) + " '" + ch.topic + "' of type '" +
                 ch.schema_name +
                 "' is not accepted (geometry_msgs/msg/PoseStamped on /goal_pose; PoseStamped "
                 "or PoseWithCovarianceStamped on /initialpose; geometry_msgs/msg/PointStamped "
                 "on /clicked_point)");
      return;
    }
    c.channels[ch.id] = out;
  }

  void on_binary(Hdl h, Client& c, const uint8_t* data, std::size_t size) {
    using namespace ffrs::bridge;
    const BinaryMessage msg = parse_binary(data, size);
    if (const auto* e = std::get_if<ParseError>(&msg)) {
      status(h, StatusLevel::kError, "bad binary message: " + e->reason);
      return;
    }
    if (const auto* u = std::get_if<Unsupported>(&msg)) {
      status(h, StatusLevel::kError, "'" + u->op + "' is not offered by this server");
      return;
    }
    const auto& d = std::get<ClientMessageData>(msg);
    if (!opt_.allow_publish) {
      status(h, StatusLevel::kError,
             "client message data refused: client publishing is off on this server");
      return;
    }
    const auto it = c.channels.find(d.channel_id);
    if (it == c.channels.end()) {
      status(h, StatusLevel::kError,
             "client message data on channel " + std::to_string(d.channel_id) +
                 ", which the client has not advertised");
      return;
    }
    std::string err;
    if (it->second.sink == Sink::kGoal) {
      const auto p = decode_pose_stamped(d.payload, d.size, &err);
      if (!p) {
        status(h, StatusLevel::kError, "goal on " + it->second.topic + " refused: " + err);
        return;
      }
      write_goal(h, *p);
    } else if (it->second.sink == Sink::kFire) {
      const auto p = decode_point_stamped(d.payload, d.size, &err);
      if (!p) {
        status(h, StatusLevel::kError, "fire on " + it->second.topic + " refused: " + err);
        return;
      }
      if (!p->header.frame_id.empty() && p->header.frame_id != "map") {
        status(h, StatusLevel::kError,
               "fire on " + it->second.topic + " refused: frame '" + p->header.frame_id +
                   "' is not the map frame 'map'");
        return;
      }
      write_fire(h, *p);
    } else {
      std::optional<PoseWithCovarianceStamped> p;
      if (it->second.with_covariance) {
        p = decode_pose_with_covariance_stamped(d.payload, d.size, &err);
      } else if (auto ps = decode_pose_stamped(d.payload, d.size, &err)) {
        p = PoseWithCovarianceStamped{};
        p->pose = *ps;
      }
      if (!p) {
        status(h, StatusLevel::kError, "pose on " + it->second.topic + " refused: " + err);
        return;
      }
      write_initial_pose(h, *p);
    }
  }

  static void fill_header(const ffrs::bridge::Header& in, std::string* frame,
                          std_msgs_msg_dds__Header_* out) {
    *frame = in.frame_id.empty() ? "map" : in.frame_id;
    out->stamp.sec = in.sec;
    out->stamp.nanosec = in.nanosec;
    if (in.sec == 0 && in.nanosec == 0) ffrs::dds::now(&out->stamp.sec, &out->stamp.nanosec);
    out->frame_id = frame->data();
  }

  static void fill_pose(const ffrs::bridge::PoseStamped& in, geometry_msgs_msg_dds__Pose_* out) {
    out->position.x = in.position[0];
    out->position.y = in.position[1];
    out->position.z = in.position[2];
    out->orientation.x = in.orientation[0];
    out->orientation.y = in.orientation[1];
    out->orientation.z = in.orientation[2];
    out->orientation.w = in.orientation[3];
  }

  void write_goal(Hdl h, const ffrs::bridge::PoseStamped& p) {
    geometry_msgs_msg_dds__PoseStamped_ m{};
    std::string frame;
    fill_header(p.header, &frame, &m.header);
    fill_pose(p, &m.pose);
    const dds_return_t rc = dds_write(goal_writer_, &m);
    report_write(h, rc, "goal", p);
  }

  void write_initial_pose(Hdl h, const ffrs::bridge::PoseWithCovarianceStamped& p) {
    geometry_msgs_msg_dds__PoseWithCovarianceStamped_ m{};
    std::string frame;
    fill_header(p.pose.header, &frame, &m.header);
    fill_pose(p.pose, &m.pose.pose);
    for (int i = 0; i < 36; ++i) m.pose.covariance[i] = p.covariance[static_cast<std::size_t>(i)];
    const dds_return_t rc = dds_write(pose_writer_, &m);
    report_write(h, rc, "robot pose", p.pose);
  }

  void write_fire(Hdl h, const ffrs::bridge::PointStamped& p) {
    ffrs_msgs_msg_dds__Mission_ m{};
    std::string id = "bridge-fire-" + session_ + "-" + std::to_string(++fires_);
    std::string frame = "map";
    m.mission_id = id.data();
    m.shooter_id = const_cast<char*>(opt_.shooter_id.c_str());
    m.hose_id = const_cast<char*>(opt_.hose_id.c_str());
    // A fire mission's target is not used; its header names the frame.
    ffrs::dds::now(&m.target.header.stamp.sec, &m.target.header.stamp.nanosec);
    m.target.header.frame_id = frame.data();
    m.target.pose.orientation.w = 1.0;
    m.water_source.header = m.target.header;
    m.water_source.pose.position.x = opt_.water_source[0];
    m.water_source.pose.position.y = opt_.water_source[1];
    m.water_source.pose.orientation.z = std::sin(0.5 * opt_.water_source[2]);
    m.water_source.pose.orientation.w = std::cos(0.5 * opt_.water_source[2]);
    m.water_source_has_heading = opt_.water_source_has_heading;
    m.hose_length = opt_.hose_length;
    m.has_fire = true;
    m.fire.position.x = p.point[0];
    m.fire.position.y = p.point[1];
    m.fire.radius = opt_.fire_radius;
    const dds_return_t rc = dds_write(mission_writer_, &m);
    if (rc < 0) {
      status(h, StatusLevel::kError,
             "fire mission not written to DDS: " + std::string(dds_strretcode(rc)));
      return;
    }
    dds_publication_matched_status_t matched{};
    dds_get_publication_matched_status(mission_writer_, &matched);
    char text[200];
    std::snprintf(text, sizeof text, "fire at (%.2f, %.2f), radius %.1f m: mission %s", p.point[0],
                  p.point[1], opt_.fire_radius, id.c_str());
    if (matched.current_count == 0)
      status(h, StatusLevel::kWarning,
             std::string(text) + " written, but no coordinator reads rt/" + opt_.prefix +
                 ffrs::topics::kMission.name);
    else
      status(h, StatusLevel::kInfo, std::string(text) + " sent to the coordinator");
    std::printf("ffrs_bridge: %s written to DDS\n", text);
    std::fflush(stdout);
  }

  void report_write(Hdl h, dds_return_t rc, const char* what, const ffrs::bridge::PoseStamped& p) {
    if (rc < 0) {
      status(h, StatusLevel::kError,
             std::string(what) + " not written to DDS: " + dds_strretcode(rc));
      return;
    }
    std::printf("ffrs_bridge: %s from a client written to DDS: (%.3f, %.3f)\n", what, p.position[0],
                p.position[1]);
    std::fflush(stdout);
  }

  void shutdown() {
    std::error_code ec;
    server_.stop_listening(ec);
    for (auto& [h, c] : clients_) server_.close(h, websocketpp::close::status::going_away, "", ec);
    stop_ = true;
    dds_set_guardcondition(guard_, true);
    // Connections that do not finish their closing handshake in 2 s are dropped.
    auto timer = std::make_shared<asio::steady_timer>(io_, std::chrono::seconds(2));
    timer->async_wait([this, timer](const std::error_code&) { io_.stop(); });
  }

  Options opt_;
  ffrs::dds::Participant participant_;
  std::vector<std::unique_ptr<Channel>> channels_;
  dds_entity_t goal_writer_ = 0, pose_writer_ = 0, mission_writer_ = 0, guard_ = 0, waitset_ = 0;
  dds_entity_t markers_writer_ = 0, tf_writer_ = 0;
  ffrs::bridge::Scene scene_;  // DDS thread only
  bool scene_dirty_ = false;   // DDS thread only
  uint64_t fires_ = 0;
  asio::io_context io_;
  Server server_;
  std::map<Hdl, Client, std::owner_less<Hdl>> clients_;
  std::atomic<bool> stop_{false};
  std::string session_ = std::to_string(now_ns());
};

}  // namespace

namespace {

/// Parses "a,b[,c...]" into `count_min`..`count_max` finite numbers.
bool parse_numbers(const std::string& s, std::size_t count_min, std::size_t count_max,
                   std::vector<double>* out) {
  out->clear();
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = std::min(s.find(',', start), s.size());
    const std::string part = s.substr(start, comma - start);
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(v)) return false;
    out->push_back(v);
    start = comma + 1;
  }
  return out->size() >= count_min && out->size() <= count_max;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "ffrs_bridge: a Foxglove WebSocket server (foxglove.websocket.v1) for the ffrs topics: "
      "channels in cdr with ros2msg schemas, forwarded from DDS as received, and markers of "
      "the routes, hose, fire and zones"};
  Options o;
  std::string water_source, footprint;
  app.set_config("--config", "",
                 "read these options from a file (TOML / INI: allow-publish = true, port = 8765; "
                 "command-line options win)");
  ffrs::dds::add_participant_options(app, &o.domain, &o.prefix, &o.security,
                                     "topic prefix after rt/ (test isolation)");
  app.add_option("--address", o.address, "address to listen on (loopback by default)");
  app.add_option("--port", o.port, "WebSocket port")->check(CLI::Range(1, 65535));
  app.add_flag("--allow-publish", o.allow_publish,
               "offer clientPublish: goals on /goal_pose, robot poses on /initialpose, fires on "
               "/clicked_point (off by default; with DDS Security only for an identity "
               "permitted to command)");
  app.add_option("--name", o.name, "server name sent to clients");
  app.add_flag("!--no-markers", o.markers,
               "publish no markers and no map frame (e.g. a second bridge on the same topics)");
  app.add_option("--footprint", footprint,
                 "robot footprint drawn along the routes: length,width,rear_overhang [m]")
      ->default_str("3,2,0.5");
  app.add_option("--footprint-step", o.style.footprint_step, "[m] between footprints along a route")
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--marker-period", o.marker_period, "[s] shortest time between two marker arrays")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--fire-radius", o.fire_radius, "[m] radius of a fire published on /clicked_point")
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--water-source", water_source,
                 "water source of fire missions: x,y[,yaw_deg] [m] (needed for /clicked_point)");
  app.add_option("--shooter-id", o.shooter_id, "water-shooting robot of fire missions");
  app.add_option("--hose-id", o.hose_id, "hose robot of fire missions");
  app.add_option("--hose-length", o.hose_length, "[m] hose of fire missions (0: 300)")
      ->check(CLI::Range(0.0, 100000.0));
  int max_buffered_mib = 16;
  app.add_option("--max-client-buffer", max_buffered_mib,
                 "[MiB] data waiting for one client beyond which its messages are dropped")
      ->check(CLI::Range(1, 1024));
  CLI11_PARSE(app, argc, argv);
  o.max_buffered = static_cast<std::size_t>(max_buffered_mib) << 20;
  std::vector<double> v;
  if (!water_source.empty()) {
    if (!parse_numbers(water_source, 2, 3, &v)) {
      std::fprintf(stderr, "ffrs_bridge: --water-source expects x,y or x,y,yaw_deg, not '%s'\n",
                   water_source.c_str());
      return 2;
    }
    o.has_water_source = true;
    o.water_source[0] = v[0];
    o.water_source[1] = v[1];
    o.water_source_has_heading = v.size() == 3;
    o.water_source[2] = v.size() == 3 ? v[2] * M_PI / 180.0 : 0.0;
  }
  if (!footprint.empty()) {
    if (!parse_numbers(footprint, 3, 3, &v) || v[0] <= 0 || v[1] <= 0 || v[2] < 0 || v[2] > v[0]) {
      std::fprintf(stderr,
                   "ffrs_bridge: --footprint expects length,width,rear_overhang [m] (positive, "
                   "overhang <= length), not '%s'\n",
                   footprint.c_str());
      return 2;
    }
    o.style.footprint = {v[0], v[1], v[2]};
  }
  ffrs::dds::warn_if_no_config("ffrs_bridge");
  try {
    Bridge bridge(o);
    return bridge.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ffrs_bridge: %s\n", e.what());
    return 1;
  }
}
