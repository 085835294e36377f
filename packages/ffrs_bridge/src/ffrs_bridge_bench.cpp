// ffrs_bridge_bench: benchmark of ffrs_bridge on loopback. Starts an ffrs_bridge process (or uses
// a running one, --url), publishes over DDS and receives over WebSocket as Foxglove clients do.
//
//   --mode latency   one client subscribed to the map and the plan; a 300 m x 150 m map
//                    (--width/--height/--resolution) is published --maps times and a path of
//                    --poses poses --paths times. Latency: from the header stamp, set just
//                    before dds_write, to the client's receipt of the WebSocket message (same
//                    clock); p50, p99 and max per kind. Targets: p50 <= 5 ms, p99 <= 20 ms.
//   --mode clients   --clients clients subscribed to the plan for --duration s while --plans
//                    paths are published at an even rate; also --slow clients that subscribe
//                    and never read, and --vanish clients that subscribe and drop their
//                    connection (TCP reset) a third of the way through. Counts what every
//                    reading client received (target: nothing lost), samples the bridge's
//                    resident memory every 0.25 s (target <= 100 MiB) and measures the DDS
//                    side: dds_write time and the latency to a DDS reader in this process,
//                    which must receive every plan (target: p99 <= 20 ms, a slow client does
//                    not slow DDS).
//
// Exit code 0 when every message arrived and (with --check-targets) every target was met; 1
// otherwise; 2 for bad arguments or a bridge that does not start. --json FILE writes the figures.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include "ffrs_bridge/protocol.hpp"
#include "ffrs_dds/cli_security.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_interfaces/topics.hpp"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Path.h"

extern char** environ;

namespace {

using WsClient = websocketpp::client<websocketpp::config::asio_client>;
using Hdl = websocketpp::connection_hdl;
using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// The header stamp of a serialized (little- or big-endian XCDR) message with a std_msgs/Header
/// first [ns]; -1 when too short.
int64_t stamp_of(const uint8_t* cdr, std::size_t n) {
  if (n < 12) return -1;
  const bool le = (cdr[1] & 1) != 0;
  auto u32 = [&](std::size_t at) {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const uint32_t b = cdr[at + static_cast<std::size_t>(le ? i : 3 - i)];
      v |= b << (8 * i);
    }
    return v;
  };
  return static_cast<int64_t>(static_cast<int32_t>(u32(4))) * 1000000000LL + u32(8);
}

struct Stats {
  std::vector<double> ms;
  double q(double f) const {
    if (ms.empty()) return NAN;
    std::vector<double> v = ms;
    std::sort(v.begin(), v.end());
    const std::size_t i =
        std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(f * v.size())) - (f > 0 ? 1 : 0));
    return v[i];
  }
  double max() const { return ms.empty() ? NAN : *std::max_element(ms.begin(), ms.end()); }
  json to_json() const {
    return {{"n", ms.size()}, {"p50_ms", q(0.5)}, {"p99_ms", q(0.99)}, {"max_ms", max()}};
  }
  void print(const char* what) const {
    std::printf("%-28s n %5zu  p50 %8.3f ms  p99 %8.3f ms  max %8.3f ms\n", what, ms.size(), q(0.5),
                q(0.99), max());
  }
};

/// A reading client (websocketpp): subscribes to the named channels, records every message.
struct Reader {
  std::vector<std::string> topics;
  std::map<uint32_t, std::string> sub_topic;  // subscription id -> topic
  std::map<std::string, std::set<int64_t>> stamps;
  std::map<std::string, Stats> latency;
  std::map<std::string, Stats> to_bridge;  // stamp -> the bridge took the sample from DDS
  bool subscribed = false;
  bool closed = false;
  std::string error;
};

class Clients {
 public:
  explicit Clients(std::string url) : url_(std::move(url)) {
    ws_.clear_access_channels(websocketpp::log::alevel::all);
    ws_.clear_error_channels(websocketpp::log::elevel::all);
    ws_.init_asio(&io_);
    ws_.set_tcp_post_init_handler([this](Hdl h) {
      std::error_code ec;
      auto con = ws_.get_con_from_hdl(h, ec);
      if (!ec) con->get_raw_socket().set_option(asio::ip::tcp::no_delay(true), ec);
    });
  }
  ~Clients() { stop(); }

  /// Adds a client subscribing to `topics` (full channel names).
  std::size_t add(const std::vector<std::string>& topics) {
    std::size_t i = 0;
    {
      std::lock_guard<std::mutex> lock(mu_);
      readers_.push_back(std::make_unique<Reader>());
      readers_.back()->topics = topics;
      i = readers_.size() - 1;
    }
    asio::post(io_, [this, i] { connect(i); });
    return i;
  }
  void start() {
    if (!thread_.joinable()) thread_ = std::thread([this] { io_.run(); });
  }
  void stop() {
    work_.reset();
    io_.stop();
    if (thread_.joinable()) thread_.join();
  }
  template <typename F>
  auto with(std::size_t i, F f) {
    std::lock_guard<std::mutex> lock(mu_);
    return f(*readers_[i]);
  }

 private:
  void connect(std::size_t i) {
    std::error_code ec;
    auto con = ws_.get_connection(url_, ec);
    if (ec) {
      std::lock_guard<std::mutex> lock(mu_);
      readers_[i]->error = ec.message();
      return;
    }
    con->add_subprotocol(ffrs::bridge::kSubprotocol);
    con->set_message_handler([this, i](Hdl h, WsClient::message_ptr m) { on_message(i, h, m); });
    con->set_close_handler([this, i](Hdl) {
      std::lock_guard<std::mutex> l(mu_);
      readers_[i]->closed = true;
    });
    con->set_fail_handler([this, i](Hdl) {
      std::lock_guard<std::mutex> l(mu_);
      readers_[i]->error = "connection failed";
    });
    ws_.connect(con);
  }

  void on_message(std::size_t i, Hdl h, const WsClient::message_ptr& m) {
    const int64_t now = wall_ns();
    const std::string& p = m->get_payload();
    std::lock_guard<std::mutex> lock(mu_);
    Reader& r = *readers_[i];
    if (m->get_opcode() == websocketpp::frame::opcode::text) {
      json j = json::parse(p, nullptr, false);
      if (j.is_discarded() || !j.contains("op")) return;
      if (j["op"] == "advertise") {
        json subs = json::array();
        uint32_t id = 1;
        for (const auto& ch : j["channels"])
          for (const auto& t : r.topics)
            if (ch["topic"] == t) {
              subs.push_back({{"id", id}, {"channelId", ch["id"]}});
              r.sub_topic[id++] = t;
            }
        std::error_code ec;
        ws_.send(h, json{{"op", "subscribe"}, {"subscriptions", subs}}.dump(),
                 websocketpp::frame::opcode::text, ec);
        r.subscribed = !ec && r.sub_topic.size() == r.topics.size();
        if (!r.subscribed) r.error = "not every channel advertised";
      } else if (j["op"] == "status" && j.value("level", 0) == 2) {
        r.error = j.value("message", "");
      }
      return;
    }
    const auto* b = reinterpret_cast<const uint8_t*>(p.data());
    if (p.size() < ffrs::bridge::kMessageDataHeader || b[0] != 1) return;
    const uint32_t sub = b[1] | (b[2] << 8) | (b[3] << 16) | (static_cast<uint32_t>(b[4]) << 24);
    const auto it = r.sub_topic.find(sub);
    if (it == r.sub_topic.end()) return;
    const int64_t stamp =
        stamp_of(b + ffrs::bridge::kMessageDataHeader, p.size() - ffrs::bridge::kMessageDataHeader);
    uint64_t took = 0;
    for (int k = 7; k >= 0; --k) took = (took << 8) | b[5 + k];
    if (r.stamps[it->second].insert(stamp).second) {
      r.latency[it->second].ms.push_back(static_cast<double>(now - stamp) * 1e-6);
      r.to_bridge[it->second].ms.push_back(static_cast<double>(static_cast<int64_t>(took) - stamp) *
                                           1e-6);
    }
  }

  std::string url_;
  asio::io_context io_;
  asio::executor_work_guard<asio::io_context::executor_type> work_ = asio::make_work_guard(io_);
  WsClient ws_;
  std::mutex mu_;
  std::vector<std::unique_ptr<Reader>> readers_;
  std::thread thread_;
};

// ---- raw clients that stop reading or vanish -------------------------------------------------

bool send_all(int fd, const std::string& s) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::send(fd, s.data() + off, s.size() - off, MSG_NOSIGNAL);
    if (n <= 0) return false;
    off += static_cast<std::size_t>(n);
  }
  return true;
}

bool recv_n(int fd, uint8_t* out, std::size_t n) {
  std::size_t off = 0;
  while (off < n) {
    const ssize_t k = ::recv(fd, out + off, n - off, 0);
    if (k <= 0) return false;
    off += static_cast<std::size_t>(k);
  }
  return true;
}

/// One unmasked server frame's payload (no fragmentation: the bridge sends whole messages).
bool read_frame(int fd, std::string* payload, int* opcode) {
  uint8_t h[2];
  if (!recv_n(fd, h, 2)) return false;
  *opcode = h[0] & 0x0f;
  uint64_t len = h[1] & 0x7f;
  if (len == 126 || len == 127) {
    uint8_t e[8];
    const std::size_t k = len == 126 ? 2 : 8;
    if (!recv_n(fd, e, k)) return false;
    len = 0;
    for (std::size_t i = 0; i < k; ++i) len = (len << 8) | e[i];
  }
  if (len > (64u << 20)) return false;
  payload->resize(len);
  return recv_n(fd, reinterpret_cast<uint8_t*>(payload->data()), len);
}

/// A masked client text frame.
std::string text_frame(const std::string& text) {
  std::string f;
  f.push_back(static_cast<char>(0x81));
  const std::size_t n = text.size();
  if (n < 126) {
    f.push_back(static_cast<char>(0x80 | n));
  } else {
    f.push_back(static_cast<char>(0x80 | 126));
    f.push_back(static_cast<char>((n >> 8) & 0xff));
    f.push_back(static_cast<char>(n & 0xff));
  }
  const uint8_t mask[4] = {0x12, 0x34, 0x56, 0x78};
  for (uint8_t m : mask) f.push_back(static_cast<char>(m));
  for (std::size_t i = 0; i < n; ++i) f.push_back(static_cast<char>(text[i] ^ mask[i % 4]));
  return f;
}

/// Connects, handshakes, subscribes to `topic` and returns the socket (-1 on failure). Its
/// receive buffer is small, so that it fills soon once the client stops reading.
int raw_subscriber(int port, const std::string& topic, std::string* err) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  const int small = 4096;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    *err = std::string("connect: ") + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  const std::string req = "GET / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                          "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                          "Sec-WebSocket-Key: ZmZyc2JyaWRnZWJlbmNoMQ==\r\n"
                          "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: " +
                          std::string(ffrs::bridge::kSubprotocol) + "\r\n\r\n";
  std::string resp;
  char c;
  if (!send_all(fd, req)) *err = "handshake not sent";
  while (err->empty() && resp.find("\r\n\r\n") == std::string::npos) {
    if (::recv(fd, &c, 1, 0) != 1) *err = "no handshake answer";
    resp.push_back(c);
  }
  if (err->empty() && resp.find(" 101 ") == std::string::npos) *err = "handshake refused";
  std::string payload;
  int op = 0;
  while (err->empty()) {
    if (!read_frame(fd, &payload, &op)) {
      *err = "no advertise";
      break;
    }
    if (op != 1) continue;
    const json j = json::parse(payload, nullptr, false);
    if (j.is_discarded() || j.value("op", "") != "advertise") continue;
    for (const auto& ch : j["channels"])
      if (ch["topic"] == topic) {
        const json sub = {{"op", "subscribe"},
                          {"subscriptions", {{{"id", 1}, {"channelId", ch["id"]}}}}};
        if (!send_all(fd, text_frame(sub.dump()))) *err = "subscribe not sent";
        return err->empty() ? fd : (::close(fd), -1);
      }
    *err = "channel " + topic + " not advertised";
  }
  ::close(fd);
  return -1;
}

/// Drops a connection with a TCP reset (no closing handshake): a client that vanished.
void vanish(int fd) {
  linger l{1, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_LINGER, &l, sizeof l);
  ::close(fd);
}

// ---- the bridge process and what is published --------------------------------------------

long rss_kib(pid_t pid, const char* key = "VmRSS:") {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + std::strlen(key));
  return -1;
}

/// A 300 m x 150 m yard by default: free, with a few blocked buildings.
struct MapMsg {
  std::vector<int8_t> cells;
  std::string frame = "map";
  nav_msgs_msg_dds__OccupancyGrid_ msg{};
  MapMsg(uint32_t w, uint32_t h, float res) : cells(static_cast<std::size_t>(w) * h, 0) {
    for (uint32_t r = 0; r < h; ++r)
      for (uint32_t c = 0; c < w; ++c)
        if ((c / 40) % 3 == 1 && (r / 30) % 2 == 1)
          cells[static_cast<std::size_t>(r) * w + c] = 100;
    msg.header.frame_id = frame.data();
    msg.info.resolution = res;
    msg.info.width = w;
    msg.info.height = h;
    msg.info.origin.orientation.w = 1;
    msg.data._buffer = cells.data();
    msg.data._length = msg.data._maximum = static_cast<uint32_t>(cells.size());
  }
};

/// A path of `n` poses 0.5 m apart across the yard.
struct PathMsg {
  std::vector<geometry_msgs_msg_dds__PoseStamped_> poses;
  std::string frame = "map";
  nav_msgs_msg_dds__Path_ msg{};
  explicit PathMsg(std::size_t n) : poses(n) {
    for (std::size_t i = 0; i < n; ++i) {
      auto& p = poses[i];
      p.header.frame_id = frame.data();
      const double s = 0.5 * static_cast<double>(i);
      p.pose.position.x = 10 + std::fmod(s, 280.0);
      p.pose.position.y = 10 + 20 * std::floor(s / 280.0);
      p.pose.orientation.w = 1;
    }
    msg.header.frame_id = frame.data();
    msg.poses._buffer = poses.data();
    msg.poses._length = msg.poses._maximum = static_cast<uint32_t>(n);
  }
};

template <typename M>
void stamp_now(M* m, int64_t* last) {
  int64_t t = wall_ns();
  if (t <= *last) t = *last + 1;
  *last = t;
  m->header.stamp.sec = static_cast<int32_t>(t / 1000000000LL);
  m->header.stamp.nanosec = static_cast<uint32_t>(t % 1000000000LL);
}

bool wait_until(double seconds, const std::function<bool()>& pred) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

std::string self_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  std::string p(buf, static_cast<std::size_t>(n));
  return p.substr(0, p.rfind('/'));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ffrs_bridge_bench: latency, clients and memory of ffrs_bridge on loopback"};
  std::string mode = "latency", bridge, url, json_out, bridge_log = "/dev/null";
  int domain = 0, port = 18766, clients = 10, slow = 1, vanishing = 1;
  int maps = 20, paths = 500, plans = 1000;
  std::size_t poses = 600;
  uint32_t width = 300, height = 150;
  float resolution = 1.0f;
  double duration = 60, interval = 0.02;
  std::string prefix = "bridge_bench" + std::to_string(::getpid()) + "/";
  bool check_targets = false;
  app.add_option("--mode", mode, "latency or clients")
      ->check(CLI::IsMember({"latency", "clients"}));
  app.add_option("--bridge", bridge, "ffrs_bridge executable (default: beside this tool)");
  app.add_option("--url", url, "use a running bridge instead (ws://host:port; no memory figures)");
  ffrs::dds::add_participant_options(app, &domain, &prefix, nullptr);
  app.add_option("--port", port, "WebSocket port of the bridge started")
      ->check(CLI::Range(1, 65535));
  app.add_option("--bridge-log", bridge_log, "file for the started bridge's output");
  app.add_option("--width", width, "[cells] map width")->check(CLI::Range(1u, 20000u));
  app.add_option("--height", height, "[cells] map height")->check(CLI::Range(1u, 20000u));
  app.add_option("--resolution", resolution, "[m] map cell size")->check(CLI::Range(0.01, 10.0));
  app.add_option("--poses", poses, "poses of each path")->check(CLI::Range(2, 100000));
  app.add_option("--maps", maps, "latency: maps published")->check(CLI::Range(1, 100000));
  app.add_option("--paths", paths, "latency: paths published")->check(CLI::Range(1, 1000000));
  app.add_option("--interval", interval, "[s] latency: between two publications")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--clients", clients, "clients: reading clients")->check(CLI::Range(1, 200));
  app.add_option("--slow", slow, "clients: clients that never read")->check(CLI::Range(0, 50));
  app.add_option("--vanish", vanishing, "clients: clients that drop their connection")
      ->check(CLI::Range(0, 50));
  app.add_option("--plans", plans, "clients: paths published")->check(CLI::Range(1, 1000000));
  app.add_option("--duration", duration, "[s] clients: over this long")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_flag("--check-targets", check_targets,
               "exit 1 when a latency / memory target is missed (not only on lost messages)");
  app.add_option("--json", json_out, "write the figures to this file");
  CLI11_PARSE(app, argc, argv);
  ffrs::dds::warn_if_no_config("ffrs_bridge_bench");

  pid_t pid = -1;
  if (url.empty()) {
    if (bridge.empty()) bridge = self_dir() + "/ffrs_bridge";
    std::vector<std::string> args = {bridge, "--domain", std::to_string(domain), "--prefix",
                                     prefix, "--port",   std::to_string(port)};
    std::vector<char*> av;
    for (auto& s : args) av.push_back(s.data());
    av.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, bridge_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    if (posix_spawn(&pid, bridge.c_str(), &fa, nullptr, av.data(), environ) != 0) {
      std::fprintf(stderr, "ffrs_bridge_bench: cannot start %s: %s\n", bridge.c_str(),
                   std::strerror(errno));
      return 2;
    }
    posix_spawn_file_actions_destroy(&fa);
    url = "ws://127.0.0.1:" + std::to_string(port);
  }
  auto stop_bridge = [&] {
    if (pid > 0) {
      ::kill(pid, SIGINT);
      int st = 0;
      ::waitpid(pid, &st, 0);
      pid = -1;
    }
  };
  const std::string plan_topic = "/" + prefix + ffrs::topics::kPlan.name;
  const std::string map_topic = "/" + prefix + ffrs::topics::kMap.name;

  json out = {{"mode", mode}, {"url", url}};
  bool ok = true, targets = true;
  try {
    ffrs::dds::Participant dp(static_cast<dds_domainid_t>(domain));
    const dds_entity_t plan_w = dp.writer(&nav_msgs_msg_dds__Path__desc,
                                          ffrs::dds::ros_topic(prefix, ffrs::topics::kPlan.name),
                                          ffrs::topics::kPlan.profile);
    Clients ws(url);
    int64_t last_stamp = 0;
    PathMsg path(poses);
    if (mode == "latency") {
      const dds_entity_t map_w = dp.writer(&nav_msgs_msg_dds__OccupancyGrid__desc,
                                           ffrs::dds::ros_topic(prefix, ffrs::topics::kMap.name),
                                           ffrs::topics::kMap.profile);
      MapMsg map(width, height, resolution);
      std::size_t c = 0;
      bool subscribed = false;
      for (int attempt = 0; attempt < 50 && !subscribed; ++attempt) {
        Clients* w = &ws;
        c = w->add({map_topic, plan_topic});
        w->start();
        subscribed =
            wait_until(1.0, [&] { return w->with(c, [](Reader& r) { return r.subscribed; }); });
      }
      if (!subscribed || !ffrs::dds::wait_for_readers(map_w, 1, 10) ||
          !ffrs::dds::wait_for_readers(plan_w, 1, 10)) {
        std::fprintf(stderr, "ffrs_bridge_bench: the bridge at %s did not serve in time\n",
                     url.c_str());
        stop_bridge();
        return 2;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      const auto period = std::chrono::duration<double>(interval);
      std::set<int64_t> sent_maps, sent_paths;
      auto next = Clock::now();
      const int total = maps + paths;
      for (int i = 0; i < total; ++i) {
        // Maps spread among the paths.
        const bool is_map =
            static_cast<long>(i) * maps / total != static_cast<long>(i + 1) * maps / total;
        if (is_map) {
          stamp_now(&map.msg, &last_stamp);
          ffrs::dds::check(dds_write(map_w, &map.msg), "dds_write map");
          sent_maps.insert(last_stamp);
        } else {
          stamp_now(&path.msg, &last_stamp);
          ffrs::dds::check(dds_write(plan_w, &path.msg), "dds_write path");
          sent_paths.insert(last_stamp);
        }
        next += std::chrono::duration_cast<Clock::duration>(period);
        std::this_thread::sleep_until(next);
      }
      wait_until(3, [&] {
        return ws.with(c, [&](Reader& r) {
          return r.stamps[map_topic].size() >= sent_maps.size() + 1 ||
                 (r.latency[map_topic].ms.size() >= sent_maps.size() &&
                  r.latency[plan_topic].ms.size() >= sent_paths.size());
        });
      });
      ws.with(c, [&](Reader& r) {
        auto count = [&](const std::string& t, const std::set<int64_t>& sent, Stats* s, Stats* b) {
          std::size_t got = 0;
          const auto& rec = r.stamps[t];
          for (int64_t v : sent) got += rec.count(v);
          // Latencies of the samples published in this run (not a cached one from before).
          *s = r.latency[t];
          *b = r.to_bridge[t];
          for (Stats* x : {s, b})
            if (x->ms.size() > got)
              x->ms.erase(x->ms.begin(), x->ms.end() - static_cast<long>(got));
          return got;
        };
        Stats ms, ps, mb, pb;
        const std::size_t got_maps = count(map_topic, sent_maps, &ms, &mb);
        const std::size_t got_paths = count(plan_topic, sent_paths, &ps, &pb);
        std::printf(
            "ffrs_bridge_bench latency: %s, map %u x %u cells of %.2f m (%.0f m x %.0f m), "
            "paths of %zu poses, one publication every %.0f ms\n",
            url.c_str(), width, height, resolution, width * resolution, height * resolution, poses,
            interval * 1e3);
        ms.print("map: DDS -> WebSocket");
        mb.print("  of which DDS -> bridge");
        ps.print("path: DDS -> WebSocket");
        pb.print("  of which DDS -> bridge");
        std::printf("received: maps %zu / %zu, paths %zu / %zu\n", got_maps, sent_maps.size(),
                    got_paths, sent_paths.size());
        out["map"] = ms.to_json();
        out["path"] = ps.to_json();
        out["map_dds_to_bridge"] = mb.to_json();
        out["path_dds_to_bridge"] = pb.to_json();
        out["map_cells"] = {width, height};
        out["resolution_m"] = resolution;
        out["path_poses"] = poses;
        out["received"] = {{"maps", got_maps},
                           {"maps_sent", sent_maps.size()},
                           {"paths", got_paths},
                           {"paths_sent", sent_paths.size()}};
        if (!r.error.empty()) std::printf("client error: %s\n", r.error.c_str());
        // Map and path are latched (KEEP_LAST 1): a map superseded before the bridge took it
        // is not an error of the bridge; paths published 20 ms apart all arrive.
        ok = got_paths == sent_paths.size() && got_maps > 0 && r.error.empty();
        for (const Stats* s : {&ms, &ps})
          targets = targets && s->q(0.5) <= 5.0 && s->q(0.99) <= 20.0;
      });
    } else {
      // A DDS reader in this process: every plan must reach DDS readers at their pace.
      ffrs::dds::QosSpec rq{true, true, 1000};
      const dds_entity_t dds_r =
          dp.reader(&nav_msgs_msg_dds__Path__desc,
                    ffrs::dds::ros_topic(prefix, ffrs::topics::kPlan.name), rq);
      std::vector<std::size_t> idx;
      bool subscribed = false;
      for (int attempt = 0; attempt < 50 && !subscribed; ++attempt) {
        const std::size_t c = ws.add({plan_topic});
        ws.start();
        subscribed =
            wait_until(1.0, [&] { return ws.with(c, [](Reader& r) { return r.subscribed; }); });
        if (subscribed) idx.push_back(c);
      }
      for (int i = 1; i < clients && subscribed; ++i) idx.push_back(ws.add({plan_topic}));
      const bool all = wait_until(10, [&] {
        for (std::size_t c : idx)
          if (!ws.with(c, [](Reader& r) { return r.subscribed; })) return false;
        return true;
      });
      std::string err;
      std::vector<int> slow_fds, vanish_fds;
      for (int i = 0; i < slow && err.empty(); ++i)
        slow_fds.push_back(raw_subscriber(port, plan_topic, &err));
      for (int i = 0; i < vanishing && err.empty(); ++i)
        vanish_fds.push_back(raw_subscriber(port, plan_topic, &err));
      if (!subscribed || !all || !err.empty() || !ffrs::dds::wait_for_readers(plan_w, 2, 10)) {
        std::fprintf(stderr, "ffrs_bridge_bench: clients not subscribed in time (%s)\n",
                     err.c_str());
        stop_bridge();
        return 2;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      Stats write_ms, dds_ms;
      std::set<int64_t> sent, dds_got;
      long rss_max = 0;
      std::atomic<bool> sampling{true};
      std::thread sampler([&] {
        while (sampling) {
          if (pid > 0) rss_max = std::max(rss_max, rss_kib(pid));
          std::this_thread::sleep_for(std::chrono::milliseconds(250));
        }
      });
      auto drain_dds = [&] {
        ffrs::dds::take_each<nav_msgs_msg_dds__Path_>(dds_r, [&](const nav_msgs_msg_dds__Path_& m) {
          const int64_t t =
              static_cast<int64_t>(m.header.stamp.sec) * 1000000000LL + m.header.stamp.nanosec;
          if (dds_got.insert(t).second)
            dds_ms.ms.push_back(static_cast<double>(wall_ns() - t) * 1e-6);
        });
      };
      const auto t0 = Clock::now();
      const double gap = duration / plans;
      bool vanished = false;
      for (int i = 0; i < plans; ++i) {
        const auto due = t0 + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(gap * i));
        while (Clock::now() < due) {
          drain_dds();
          std::this_thread::sleep_for(
              std::min<Clock::duration>(due - Clock::now(), std::chrono::milliseconds(1)));
        }
        if (!vanished && i >= plans / 3) {
          for (int fd : vanish_fds) vanish(fd);
          vanished = true;
        }
        stamp_now(&path.msg, &last_stamp);
        const auto w0 = Clock::now();
        ffrs::dds::check(dds_write(plan_w, &path.msg), "dds_write path");
        write_ms.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - w0).count());
        sent.insert(last_stamp);
      }
      const double publish_s = std::chrono::duration<double>(Clock::now() - t0).count();
      wait_until(5, [&] {
        drain_dds();
        for (std::size_t c : idx)
          if (ws.with(c, [&](Reader& r) { return r.stamps[plan_topic].size(); }) < sent.size())
            return false;
        return dds_got.size() >= sent.size();
      });
      sampling = false;
      sampler.join();
      const long hwm = pid > 0 ? rss_kib(pid, "VmHWM:") : -1;
      Stats ws_ms, bridge_ms;
      std::size_t worst = sent.size();
      json per = json::array();
      for (std::size_t c : idx)
        ws.with(c, [&](Reader& r) {
          std::size_t got = 0;
          for (int64_t v : sent) got += r.stamps[plan_topic].count(v);
          worst = std::min(worst, got);
          ws_ms.ms.insert(ws_ms.ms.end(), r.latency[plan_topic].ms.begin(),
                          r.latency[plan_topic].ms.end());
          bridge_ms.ms.insert(bridge_ms.ms.end(), r.to_bridge[plan_topic].ms.begin(),
                              r.to_bridge[plan_topic].ms.end());
          per.push_back({{"received", got}, {"closed", r.closed}, {"error", r.error}});
          if (!r.error.empty() || r.closed) ok = false;
        });
      std::size_t dds_n = 0;
      for (int64_t v : sent) dds_n += dds_got.count(v);
      std::printf(
          "ffrs_bridge_bench clients: %s, %zu reading clients, %d never reading, %d "
          "dropping their connection; %zu paths of %zu poses in %.1f s\n",
          url.c_str(), idx.size(), slow, vanishing, sent.size(), poses, publish_s);
      ws_ms.print("path: DDS -> WebSocket");
      bridge_ms.print("  of which DDS -> bridge");
      dds_ms.print("path: DDS -> DDS reader");
      write_ms.print("dds_write");
      std::printf("received by every reading client: at least %zu / %zu; DDS reader %zu / %zu\n",
                  worst, sent.size(), dds_n, sent.size());
      if (pid > 0)
        std::printf("bridge resident memory: max %.1f MiB sampled, peak (VmHWM) %.1f MiB\n",
                    rss_max / 1024.0, hwm / 1024.0);
      out["clients"] = idx.size();
      out["slow"] = slow;
      out["vanish"] = vanishing;
      out["paths_sent"] = sent.size();
      out["path_poses"] = poses;
      out["publish_s"] = publish_s;
      out["ws_latency"] = ws_ms.to_json();
      out["dds_to_bridge"] = bridge_ms.to_json();
      out["dds_latency"] = dds_ms.to_json();
      out["dds_write"] = write_ms.to_json();
      out["min_received"] = worst;
      out["dds_received"] = dds_n;
      out["per_client"] = per;
      out["rss_max_mib"] = rss_max / 1024.0;
      out["rss_peak_mib"] = hwm / 1024.0;
      ok = ok && worst == sent.size() && dds_n == sent.size();
      targets = (pid <= 0 || hwm <= 100 * 1024) && dds_ms.q(0.99) <= 20.0;
      for (int fd : slow_fds) ::close(fd);
    }
    ws.stop();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ffrs_bridge_bench: %s\n", e.what());
    stop_bridge();
    return 2;
  }
  if (pid > 0) {
    int st = 0;
    ::kill(pid, SIGINT);
    ::waitpid(pid, &st, 0);
    out["bridge_exit"] = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) ok = false;
  }
  out["all_received"] = ok;
  out["targets_met"] = targets;
  std::printf("%s; targets %s\n", ok ? "all messages received" : "MESSAGES LOST or errors",
              targets ? "met" : "MISSED");
  if (!json_out.empty()) std::ofstream(json_out) << out.dump(1) << "\n";
  return ok && (targets || !check_targets) ? 0 : 1;
}
