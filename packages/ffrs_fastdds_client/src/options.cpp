#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "ffrs_fastdds_client/client.hpp"
#include "ffrs_io/pose_text.hpp"

namespace ffrs::fastdds_client {

namespace {

bool parse_double(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(d)) return false;
  *v = d;
  return true;
}

bool parse_int(const std::string& s, long min, long max, int* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long l = std::strtol(s.c_str(), &end, 10);
  if (errno != 0 || end != s.c_str() + s.size() || l < min || l > max) return false;
  *v = static_cast<int>(l);
  return true;
}

}  // namespace

std::string usage() {
  return
      "usage: ffrs_fastdds_client --map MAP.yaml --start x,y,yaw_deg --goal x,y,yaw_deg\n"
      "                           [--domain N] [--prefix P] [--timeout S] [--request-id ID]\n"
      "                           [--use-goal-pose] [--path-out FILE] [--robot-id ID]\n"
      "                           [--smoother NAME] [--time-budget S]\n"
      "\n"
      "Talks to the ffrs planner as a ROS 2 node would, over Fast DDS with ROS 2 names:\n"
      "publishes the map on rt/<P>map (nav_msgs/OccupancyGrid, reliable, transient local),\n"
      "sends a PlanRequest on rt/<P>ffrs/plan_request (or, with --use-goal-pose, the start on\n"
      "rt/<P>initialpose and the goal on rt/<P>goal_pose, as rviz2 does), and waits for the\n"
      "PlanStatus with the same request id on rt/<P>ffrs/plan_status and the Path on rt/<P>plan.\n"
      "\n"
      "  --map FILE         map_server YAML map (required)\n"
      "  --start x,y,yaw    start pose [m, m, deg] (required)\n"
      "  --goal x,y,yaw     goal pose [m, m, deg] (required)\n"
      "  --domain N         DDS domain id, 0..232 (default 0)\n"
      "  --prefix P         inserted after \"rt/\" in every topic name, e.g. \"t1/\"\n"
      "  --timeout S        overall deadline in seconds (default 20)\n"
      "  --request-id ID    PlanRequest id (default: generated); goal_pose answers carry\n"
      "                     \"goal_pose/<sec>.<nanosec>\" of the goal's stamp instead\n"
      "  --use-goal-pose    send initialpose + goal_pose instead of a PlanRequest\n"
      "  --path-out FILE    write the received path as CSV seq,x,y,yaw\n"
      "  --robot-id ID      PlanRequest robot id (default: the planner's robot)\n"
      "  --smoother NAME    PlanRequest smoother: original or proposed (default: planner's)\n"
      "  --time-budget S    PlanRequest time budget in seconds (default: planner's)\n"
      "  --help             this text\n"
      "\n"
      "Output: \"status: <name>\", \"reason: ...\", \"length: ... m\", \"points: N\", and for ok\n"
      "\"path poses: N\" and \"path ends at goal: yes|no\" (within 1e-3 m).\n"
      "Exit code: 0 status ok with a path, 1 any other status, 2 usage or set-up error,\n"
      "3 timeout (\"timeout: no status received\").\n"
      "\n"
      "Transports: the tool sets none itself. Fast DDS reads them from the XML profile named by\n"
      "FASTRTPS_DEFAULT_PROFILES_FILE; on development and CI machines point it at the loopback\n"
      "profile, e.g. FASTRTPS_DEFAULT_PROFILES_FILE=config/fastdds-loopback.xml (and\n"
      "CYCLONEDDS_URI=file://$PWD/config/cyclonedds-loopback.xml for the planner). Without it\n"
      "Fast DDS uses its default transports on every interface.\n";
}

bool parse_pose(const std::string& text, ffrs::Pose2D* pose, std::string* error) {
  const auto p = ffrs::io::parse_pose_deg(text, error);
  if (p) *pose = *p;
  return p.has_value();
}

std::optional<ClientOptions> parse_args(int argc, const char* const* argv, std::string* error) {
  ClientOptions o;
  bool have_start = false;
  bool have_goal = false;
  auto fail = [&](const std::string& msg) -> std::optional<ClientOptions> {
    if (error) *error = msg;
    return std::nullopt;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](std::string* v) {
      if (i + 1 >= argc) return false;
      *v = argv[++i];
      return true;
    };
    std::string v;
    std::string perr;
    if (arg == "--help" || arg == "-h") {
      o.help = true;
    } else if (arg == "--use-goal-pose") {
      o.use_goal_pose = true;
    } else if (arg == "--map" || arg == "--start" || arg == "--goal" || arg == "--domain" ||
               arg == "--prefix" || arg == "--timeout" || arg == "--request-id" ||
               arg == "--path-out" || arg == "--robot-id" || arg == "--smoother" ||
               arg == "--time-budget") {
      if (!value(&v)) return fail(arg + " needs a value");
      if (arg == "--map") {
        o.map_yaml = v;
      } else if (arg == "--start") {
        if (!parse_pose(v, &o.start, &perr)) return fail("--start: " + perr);
        have_start = true;
      } else if (arg == "--goal") {
        if (!parse_pose(v, &o.goal, &perr)) return fail("--goal: " + perr);
        have_goal = true;
      } else if (arg == "--domain") {
        if (!parse_int(v, 0, 232, &o.domain)) return fail("--domain: expected 0..232");
      } else if (arg == "--prefix") {
        o.prefix = v;
      } else if (arg == "--timeout") {
        if (!parse_double(v, &o.timeout_s) || o.timeout_s <= 0.0 || o.timeout_s > 86400.0) {
          return fail("--timeout: expected seconds in (0, 86400]");
        }
      } else if (arg == "--request-id") {
        o.request_id = v;
      } else if (arg == "--path-out") {
        o.path_out = v;
      } else if (arg == "--robot-id") {
        o.robot_id = v;
      } else if (arg == "--smoother") {
        o.smoother = v;
      } else if (arg == "--time-budget") {
        if (!parse_double(v, &o.time_budget_s)) return fail("--time-budget: expected seconds");
      }
    } else {
      return fail("unknown argument \"" + arg + "\"");
    }
  }
  if (o.help) return o;
  if (o.map_yaml.empty()) return fail("--map is required");
  if (!have_start) return fail("--start is required");
  if (!have_goal) return fail("--goal is required");
  if (o.use_goal_pose && !o.request_id.empty()) {
    return fail("--request-id cannot be used with --use-goal-pose (the planner names the "
                "request after the goal's stamp)");
  }
  return o;
}

}  // namespace ffrs::fastdds_client
