// ffrs_load: load and limit test of the planner component over DDS on loopback. Starts an
// ffrs_planner process (or watches one already running, --pid), publishes a map, then sends
// plan requests at a fixed rate for a fixed time over several robot ids (random collision-free
// start and goal poses of the map) and checks that every request gets exactly one terminal
// status, that the latest request of each robot is served (planned, or failed with a reason
// other than "superseded"), that the planner stays up and that its resident memory stays
// bounded (sampled from /proc every second). Optionally it then sends oversized input (a map
// claiming a huge size or carrying a huge data sequence, a request with a huge id) and checks
// that each is rejected with a reason and the planner keeps serving within its memory limit.
// Exit code 0 when every check passes, 1 when one fails, 2 for bad arguments.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ffrs_core/collision_checker.hpp"
#include "ffrs_dds/cli_security.hpp"
#include "ffrs_dds/convert.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_dds/planner_client.hpp"
#include "ffrs_io/map_io.hpp"
#include "ffrs_io/proc_status.hpp"
#include "ffrs_msgs/msg/PlanRequest.h"
#include "ffrs_msgs/msg/PlanStatus.h"
#include "nav_msgs/msg/OccupancyGrid.h"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;

bool alive(pid_t pid, bool child) {
  if (child) {
    int st = 0;
    return waitpid(pid, &st, WNOHANG) == 0;
  }
  return kill(pid, 0) == 0;
}

struct Answer {
  std::string name, reason;
  int count = 0;            // statuses received for the id (must be 1)
  Clock::time_point first;  // when the first status was taken
  std::string planner;      // the instance that answered first
  double total_ms = 0;      // the planner core's time for it [ms]
};

/// Terminal statuses are everything but "accepted" (which only maps get).
class StatusCollector {
 public:
  explicit StatusCollector(dds_entity_t reader) : r_(reader) {}
  /// Takes every available status.
  void poll() {
    ffrs::dds::take_each<ffrs_msgs_msg_dds__PlanStatus_>(r_, [&](const auto& m) {
      const std::string id = m.request_id ? m.request_id : "";
      Answer& a = answers_[id];
      a.name = m.status_name ? m.status_name : "?";
      a.reason = m.reason ? m.reason : "";
      if (a.count++ == 0) {
        a.first = Clock::now();
        a.planner = m.planner_id ? m.planner_id : "";
        a.total_ms = m.total_ms;
      }
    });
  }
  /// Polls until `id` has a status or the timeout passes.
  const Answer* wait(const std::string& id, double timeout_s) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < end) {
      poll();
      auto it = answers_.find(id);
      if (it != answers_.end()) return &it->second;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return nullptr;
  }
  std::map<std::string, Answer>& answers() { return answers_; }

 private:
  dds_entity_t r_;
  std::map<std::string, Answer> answers_;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ffrs_load: load and oversized-input test of the ffrs planner over DDS"};
  std::string planner_exe, config, map_path, prefix, rss_csv, planner_log;
  int domain = 0, robots = 5, seed = 1, oversize_request = 0;
  bool expect_drop = false;
  pid_t attach_pid = 0;
  double rate = 50, duration = 60, drain = 30, time_budget = 0, max_rss = 1024, max_growth = 64;
  std::vector<std::int64_t> oversize_map;
  std::vector<double> hog;
  double hog_interval = 0.5, max_distance = 0;
  int planners = 1;
  app.add_option("--planner", planner_exe, "ffrs_planner executable to start");
  app.add_option("--pid", attach_pid, "watch this running planner instead of starting one");
  app.add_option("--config", config, "planner config YAML (with --planner)");
  app.add_option("--planner-log", planner_log, "the started planner's output (default: ours)");
  app.add_option("--map", map_path, "map YAML (published, and the source of random poses)")
      ->required();
  ffrs::dds::add_participant_options(app, &domain, &prefix, nullptr,
                                     "topic prefix after rt/ (default: load<pid>/)");
  app.add_option("--rate", rate, "requests per second")->check(CLI::Range(0.1, 10000.0));
  app.add_option("--duration", duration, "seconds of load (0: none)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--robots", robots, "robot ids the requests cycle through")
      ->check(CLI::Range(1, 1000));
  app.add_option("--seed", seed, "random poses seed");
  app.add_option("--time-budget", time_budget, "request time budget [s] (0: the planner's)");
  app.add_option("--drain", drain, "seconds to wait for the last statuses");
  app.add_option("--max-distance", max_distance,
                 "goals within this distance [m] of their start (0: anywhere on the map)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--hog", hog,
                 "during the load, robot 'hog' sends this hard request (start x y yaw_deg, goal "
                 "x y yaw_deg) every --hog-interval; its latencies are reported apart")
      ->expected(6);
  app.add_option("--planners", planners,
                 "planner instances sharing the robots (with --pid: the others run already)")
      ->check(CLI::Range(1, 64));
  app.add_option("--hog-interval", hog_interval, "seconds between the hog's requests")
      ->check(CLI::Range(0.01, 60.0));
  app.add_option("--max-rss-mib", max_rss, "fail when the planner's VmRSS exceeds this [MiB]");
  app.add_option("--max-growth-mib", max_growth,
                 "fail when mean VmRSS of the last 10 s exceeds the first 10 s by this [MiB]");
  app.add_option("--rss-csv", rss_csv, "write the RSS samples (t_s,rss_mib)");
  app.add_option("--oversize-map", oversize_map,
                 "after the load, send a map claiming W H cells with N data values (W H N)")
      ->expected(3);
  app.add_option("--oversize-request", oversize_request,
                 "after the load, send a plan request whose request_id has this many bytes");
  app.add_flag("--expect-drop", expect_drop,
               "oversized samples must be dropped by the planner's DDS (Internal/MaxSampleSize): "
               "no status within 5 s, the planner serving afterwards");
  CLI11_PARSE(app, argc, argv);
  if (planner_exe.empty() == (attach_pid == 0)) {
    std::fprintf(stderr, "ffrs_load: give exactly one of --planner and --pid\n");
    return 2;
  }
  ffrs::dds::warn_if_no_config("ffrs_load");
  std::string err;
  auto grid = ffrs::io::load_map_yaml(map_path, &err);
  if (!grid) {
    std::fprintf(stderr, "ffrs_load: %s\n", err.c_str());
    return 2;
  }
  if (prefix.empty()) prefix = "load" + std::to_string(getpid()) + "/";
  const bool child = attach_pid == 0;
  pid_t pid = attach_pid;
  if (child) {
    pid = ffrs::dds::spawn_planner(planner_exe, config, domain, prefix, planner_log);
    if (pid < 0) {
      std::fprintf(stderr, "ffrs_load: cannot start %s\n", planner_exe.c_str());
      return 2;
    }
  }
  // Random collision-free poses (exact footprint, 0.3 m margin).
  auto ctx = std::make_shared<const ffrs::MapContext>(*grid);
  const ffrs::CollisionChecker checker(ctx, ffrs::Footprint{}, 0.3);
  std::mt19937 rng(static_cast<unsigned>(seed));
  const double x0 = grid->origin().x, y0 = grid->origin().y;
  const double w = grid->width() * grid->resolution(), h = grid->height() * grid->resolution();
  std::uniform_real_distribution<double> ux(x0, x0 + w), uy(y0, y0 + h),
      uyaw(-ffrs::kPi, ffrs::kPi);
  auto random_pose = [&] {
    for (int k = 0; k < 100000; ++k) {
      const ffrs::Pose2D p{ux(rng), uy(rng), uyaw(rng)};
      if (checker.pose_free(p)) return p;
    }
    return ffrs::Pose2D{x0 + w / 2, y0 + h / 2, 0};
  };
  // A free pose within max_distance of `s` (anywhere when 0).
  auto random_goal = [&](const ffrs::Pose2D& s) {
    if (max_distance <= 0) return random_pose();
    std::uniform_real_distribution<double> ud(-max_distance, max_distance);
    for (int k = 0; k < 100000; ++k) {
      const ffrs::Pose2D p{s.x + ud(rng), s.y + ud(rng), uyaw(rng)};
      if (std::hypot(p.x - s.x, p.y - s.y) <= max_distance && checker.pose_free(p)) return p;
    }
    return random_pose();
  };

  int failures = 0;
  auto check = [&](bool ok, const std::string& what) {
    std::printf("%s: %s\n", ok ? "ok" : "FAIL", what.c_str());
    std::fflush(stdout);
    failures += !ok;
  };
  std::vector<std::pair<double, double>> rss;  // (t [s], VmRSS [MiB])
  try {
    using ffrs::dds::ros_topic;
    ffrs::dds::Participant p(static_cast<dds_domainid_t>(domain));
    const ffrs::dds::PlannerEndpoints planner =
        ffrs::dds::planner_endpoints(p, prefix, planners, 20);
    const dds_entity_t st_r = planner.status, map_w = planner.map, req_w = planner.request;
    StatusCollector statuses(st_r);
    std::vector<std::int8_t> storage;
    nav_msgs_msg_dds__OccupancyGrid_ m;
    const std::string frame = "map";  // the message points into it: it must outlive the write
    ffrs::dds::grid_to_msg(*grid, frame, &storage, &m);
    ffrs::dds::check(dds_write(map_w, &m), "dds_write map");
    // Every instance accepts the map (each answers "map" once).
    const auto map_end = Clock::now() + std::chrono::seconds(20);
    const Answer* a = nullptr;
    while (Clock::now() < map_end) {
      a = statuses.wait("map", 1);
      if (a && (a->name != "accepted" || a->count >= planners)) break;
    }
    if (!a || a->name != "accepted" || a->count < planners)
      throw ffrs::dds::DdsError("map not accepted by " + std::to_string(planners) +
                                " planner(s): " + (a ? a->name + " " + a->reason : "no status"));
    statuses.answers().erase("map");
    const auto t_start = Clock::now();
    auto since = [&] { return std::chrono::duration<double>(Clock::now() - t_start).count(); };
    auto sample_rss = [&] { rss.emplace_back(since(), ffrs::io::proc_status_mib(pid, "VmRSS:")); };
    sample_rss();

    auto send = [&](const std::string& id, const std::string& robot, const ffrs::Pose2D& s,
                    const ffrs::Pose2D& g) {
      ffrs_msgs_msg_dds__PlanRequest_ r{};
      r.request_id = const_cast<char*>(id.c_str());
      r.robot_id = const_cast<char*>(robot.c_str());
      r.smoother = const_cast<char*>("");
      r.has_start = true;
      r.start = ffrs::dds::pose_stamped_now(s, "map");
      r.goal = ffrs::dds::pose_stamped_now(g, "map");
      r.time_budget = time_budget;
      return dds_write(req_w, &r) >= 0;
    };
    // 1. Load.
    std::vector<std::string> sent;
    std::vector<Clock::time_point> sent_at;
    std::map<std::string, std::string> last_of_robot;
    int write_errors = 0;
    const auto period = std::chrono::duration<double>(1.0 / rate);
    const long n_requests = std::lround(duration * rate);
    double next_rss = 1.0;
    const ffrs::Pose2D hog_s = hog.empty() ? ffrs::Pose2D{}
                                           : ffrs::Pose2D{hog[0], hog[1], hog[2] * ffrs::kPi / 180},
                       hog_g = hog.empty() ? ffrs::Pose2D{}
                                           : ffrs::Pose2D{hog[3], hog[4], hog[5] * ffrs::kPi / 180};
    double next_hog = 0.0;
    long hog_n = 0;
    for (long k = 0; k < n_requests; ++k) {
      // Until the next write, take statuses every millisecond (the latencies' resolution).
      const auto next_write = t_start + std::chrono::duration_cast<Clock::duration>(period * k);
      while (Clock::now() < next_write) {
        statuses.poll();
        std::this_thread::sleep_until(
            std::min(next_write, Clock::now() + std::chrono::milliseconds(1)));
      }
      while (!hog.empty() && since() >= next_hog) {
        const std::string id = "hog/" + std::to_string(hog_n++);
        sent_at.push_back(Clock::now());
        if (!send(id, "hog", hog_s, hog_g)) ++write_errors;
        sent.push_back(id);
        last_of_robot["hog"] = id;
        next_hog += hog_interval;
      }
      const std::string robot = "robot" + std::to_string(k % robots);
      const std::string id = "load/" + std::to_string(k);
      const ffrs::Pose2D s = random_pose(), g = random_goal(s);
      sent_at.push_back(Clock::now());
      if (!send(id, robot, s, g)) ++write_errors;
      sent.push_back(id);
      last_of_robot[robot] = id;
      statuses.poll();
      if (since() >= next_rss) {
        sample_rss();
        next_rss += 1.0;
      }
    }
    const double load_s = since();
    // Drain: wait for a status of every request.
    const auto drain_end = Clock::now() + std::chrono::duration<double>(drain);
    auto missing = [&] {
      long n = 0;
      for (const auto& id : sent) n += statuses.answers().count(id) == 0;
      return n;
    };
    while (missing() > 0 && Clock::now() < drain_end && alive(pid, child)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      statuses.poll();
      if (since() >= next_rss) {
        sample_rss();
        next_rss += 1.0;
      }
    }
    sample_rss();
    if (n_requests > 0) {
      std::map<std::string, int> by_status;
      long dup = 0;
      for (const auto& id : sent) {
        auto it = statuses.answers().find(id);
        if (it == statuses.answers().end()) continue;
        by_status[it->second.name]++;
        dup += it->second.count > 1;
      }
      std::printf("load: %ld requests in %.1f s (%.1f /s) over %d robots, %d write errors\n",
                  n_requests, load_s, n_requests / std::max(load_s, 1e-9), robots, write_errors);
      if (hog_n > 0) std::printf("hog: %ld requests of robot 'hog' besides\n", hog_n);
      std::map<std::string, long> by_planner;
      for (const auto& id : sent) {
        auto it = statuses.answers().find(id);
        if (it != statuses.answers().end()) by_planner[it->second.planner]++;
      }
      std::printf("answered by:");
      for (const auto& [k, v] : by_planner) std::printf(" %s %ld", k.c_str(), v);
      std::printf("\n");
      std::printf("statuses:");
      for (const auto& [k, v] : by_status) std::printf(" %s %d", k.c_str(), v);
      std::printf("\n");
      // Latency from writing a request to taking its status (the status reader is polled every
      // millisecond during the load and every 2 ms while draining), by status and over all.
      std::map<std::string, std::vector<double>> lat;
      for (std::size_t k = 0; k < sent.size(); ++k) {
        auto it = statuses.answers().find(sent[k]);
        if (it == statuses.answers().end()) continue;
        const double ms =
            std::chrono::duration<double, std::milli>(it->second.first - sent_at[k]).count();
        if (sent[k].rfind("hog/", 0) == 0) {
          lat["hog"].push_back(ms);
          continue;
        }
        lat["all"].push_back(ms);
        lat[it->second.name].push_back(ms);
        // Requests that are easy in themselves (planned in <= 10 ms): their latency is the
        // wait for a worker, the plan and the transport.
        if (it->second.name == "ok" && it->second.total_ms <= 10.0)
          lat["easy (planned in <= 10 ms)"].push_back(ms);
      }
      for (auto& [name, values] : lat) {
        std::vector<double>& v = values;  // a lambda cannot capture a structured binding (C++17)
        std::sort(v.begin(), v.end());
        auto q = [&v](double f) { return v[std::min(v.size() - 1, std::size_t(f * v.size()))]; };
        std::printf("latency request -> status, %s (%zu): p50 %.1f ms, p99 %.1f ms, max %.1f ms\n",
                    name.c_str(), v.size(), q(0.5), q(0.99), v.back());
      }
      check(write_errors == 0, "every request written");
      check(missing() == 0,
            "every request got a status (" + std::to_string(missing()) + " without one)");
      check(dup == 0, "exactly one status per request (" + std::to_string(dup) + " with more)");
      int last_ok = 0, last_bad = 0;
      for (const auto& [robot, id] : last_of_robot) {
        auto it = statuses.answers().find(id);
        const bool served = it != statuses.answers().end() && it->second.name != "superseded" &&
                            it->second.name != "accepted";
        if (served && it->second.name == "ok") ++last_ok;
        if (!served) ++last_bad;
        std::printf("  last request of %s (%s): %s %s\n", robot.c_str(), id.c_str(),
                    it == statuses.answers().end() ? "none" : it->second.name.c_str(),
                    it == statuses.answers().end() ? "" : it->second.reason.c_str());
      }
      check(last_bad == 0, "the latest request of every robot is served (" +
                               std::to_string(last_ok) + " of " +
                               std::to_string(last_of_robot.size()) +
                               " planned, the others "
                               "failed with a reason)");
    }
    // 2. Oversized input.
    auto good_request_after = [&](const std::string& what) {
      const std::string id = "after-" + what;
      send(id, "robot0", random_pose(), random_pose());
      const Answer* ans = statuses.wait(id, 30);
      check(ans && ans->name != "superseded",
            "planner still serves after " + what + " (" + (ans ? ans->name : "no status") + ")");
    };
    if (!oversize_map.empty()) {
      const std::int64_t mw = oversize_map[0], mh = oversize_map[1], n = oversize_map[2];
      if (mw < 0 || mh < 0 || mw > UINT32_MAX || mh > UINT32_MAX || n < 0 || n > (1LL << 31))
        throw ffrs::dds::DdsError("--oversize-map: W H N out of range");
      std::vector<std::int8_t> data(static_cast<std::size_t>(n), 0);
      nav_msgs_msg_dds__OccupancyGrid_ big{};
      big.header.frame_id = const_cast<char*>("map");
      big.info.width = static_cast<uint32_t>(mw);
      big.info.height = static_cast<uint32_t>(mh);
      big.info.resolution = 1.0f;
      big.info.origin.orientation.w = 1.0;
      big.data._buffer = data.data();
      big.data._length = big.data._maximum = static_cast<uint32_t>(n);
      big.data._release = false;
      const auto t0 = Clock::now();
      const dds_return_t wrc = dds_write(map_w, &big);
      if (wrc < 0) std::printf("writing the oversized map: %s\n", dds_strretcode(wrc));
      const Answer* ans = statuses.wait("map", expect_drop ? 5 : 30);
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      std::printf("oversized map %lld x %lld cells, %lld data values: %s: %s (%.0f ms)\n",
                  static_cast<long long>(mw), static_cast<long long>(mh), static_cast<long long>(n),
                  ans ? ans->name.c_str() : "no status", ans ? ans->reason.c_str() : "", ms);
      if (expect_drop)
        check(wrc >= 0 && !ans, "oversized map written and dropped by DDS before the planner");
      else
        check(ans && ans->name == "bad_map" && !ans->reason.empty(),
              "oversized map rejected with a reason");
      statuses.answers().erase("map");
      sample_rss();
      // The valid map again (the rejected one did not replace it, but keep the test honest).
      good_request_after("oversized-map");
    }
    if (oversize_request > 0) {
      const std::string id(static_cast<std::size_t>(oversize_request), 'x');
      const auto t0 = Clock::now();
      const bool written = send(id, "robot0", random_pose(), random_pose());
      // The status comes back under a shortened id.
      const std::string short_id = id.substr(0, 64) + "...";
      const Answer* ans = statuses.wait(short_id, expect_drop ? 5 : 30);
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      std::printf("request with a %d-byte id: %s: %s (%.0f ms)\n", oversize_request,
                  ans ? ans->name.c_str() : "no status", ans ? ans->reason.c_str() : "", ms);
      if (expect_drop)
        check(written && !ans, "oversized request written and dropped by DDS before the planner");
      else
        check(ans && ans->name == "invalid_input" && !ans->reason.empty(),
              "oversized request rejected with a reason");
      sample_rss();
      good_request_after("oversized-request");
    }
  } catch (const ffrs::dds::DdsError& e) {
    std::fprintf(stderr, "ffrs_load: %s\n", e.what());
    ++failures;
  }
  // Memory.
  const double hwm = ffrs::io::proc_status_mib(pid, "VmHWM:");
  std::vector<double> first, last, all;
  const double t_end = rss.empty() ? 0 : rss.back().first;
  for (const auto& [t, v] : rss) {
    if (v < 0) continue;
    all.push_back(v);
    if (t <= 10.0) first.push_back(v);
    if (t >= t_end - 10.0) last.push_back(v);
  }
  const double max_v = all.empty() ? -1 : *std::max_element(all.begin(), all.end());
  std::printf(
      "planner memory: VmRSS max %.1f MiB, mean first 10 s %.1f MiB, last 10 s %.1f MiB "
      "(%zu samples), VmHWM %.1f MiB\n",
      max_v, mean(first), mean(last), all.size(), hwm);
  if (!rss_csv.empty()) {
    std::ofstream f(rss_csv);
    f << "t_s,rss_mib\n";
    for (const auto& [t, v] : rss) f << t << ',' << v << '\n';
  }
  const bool up = alive(pid, child);
  check(up, "planner process alive");
  check(max_v > 0 && std::max(max_v, hwm) <= max_rss,
        "planner memory (VmRSS samples and the peak VmHWM) stays under " +
            std::to_string(static_cast<int>(max_rss)) + " MiB");
  check(mean(last) - mean(first) <= max_growth, "planner VmRSS grows by at most " +
                                                    std::to_string(static_cast<int>(max_growth)) +
                                                    " MiB from the first to the last 10 s");
  if (child && up) {
    kill(pid, SIGTERM);
    int st = 0;
    waitpid(pid, &st, 0);
    check(WIFEXITED(st) && WEXITSTATUS(st) == 0, "planner shuts down cleanly after the load");
  }
  std::printf("%s\n", failures == 0 ? "all load checks passed" : "load checks FAILED");
  return failures == 0 ? 0 : 1;
}
