#include "ffrs_fleet/state_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace ffrs::fleet {

PublishedPlan published_plan_of(const coordinator::MissionPlan& plan, std::int32_t sec,
                                std::uint32_t nanosec) {
  PublishedPlan pub;
  pub.mission_id = plan.mission_id;
  pub.sec = sec;
  pub.nanosec = nanosec;
  pub.shooter = plan.shooter_route;
  pub.hose = plan.hose_route;
  pub.rollback = plan.rollback_route;
  pub.laid_hose = plan.laid_hose.points;
  pub.hose_start_delay = plan.schedule.hose_start_delay;
  pub.schedule = plan.schedule.samples;
  pub.plan_ms = plan.timing.total_ms;
  pub.shooter_length = plan.shooter_length;
  pub.hose_route_length = plan.hose_route_length;
  pub.rollback_length = plan.rollback_length;
  pub.hose_used = plan.hose_used;
  pub.time_to_water = plan.mission_time;
  if (plan.fire) {
    const coordinator::FireReport& f = *plan.fire;
    pub.has_fire = true;
    pub.fire = f.fire;
    pub.robot_zone_radius = f.robot_zone_radius;
    pub.hose_zone_radius = f.hose_zone_radius;
    pub.summary = f.summary;
    std::replace(pub.summary.begin(), pub.summary.end(), '\n', ' ');
    pub.candidates.reserve(f.candidates.size());
    for (const coordinator::FireCandidate& c : f.candidates)
      pub.candidates.push_back({c.pose, static_cast<std::uint8_t>(c.verdict)});
    if (plan.state == coordinator::MissionState::kPlanned && !plan.shooter_route.empty()) {
      pub.has_shooting_pose = true;
      pub.shooting_pose = plan.shooter_route.back();
    }
  }
  return pub;
}

namespace {

constexpr const char* kStateMagic = "ffrs_coordinator_state 2";
constexpr const char* kStateMagicV1 = "ffrs_coordinator_state 1";  // without the fire lines
constexpr std::uint8_t kMaxVerdict = 11;  // CandidateVerdict::kMissionFailed

std::string hex(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

void write_path_block(std::ostringstream& os, const char* name, const Path& p) {
  os << "path " << name << ' ' << p.size() << '\n';
  for (const Pose2D& q : p) os << hex(q.x) << ' ' << hex(q.y) << ' ' << hex(q.yaw) << '\n';
}

constexpr double kMaxCoordinate = 1e6;  // [m]

bool read_double(std::istream& is, double* v) {
  std::string t;
  if (!(is >> t)) return false;
  char* end = nullptr;
  *v = std::strtod(t.c_str(), &end);
  return end && *end == '\0' && std::isfinite(*v);
}

bool write_atomically(const std::string& path, const std::string& text, std::string* error) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = "cannot write '" + tmp + "': " + std::strerror(errno);
    return false;
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      *error = "cannot write '" + tmp + "': " + std::strerror(errno);
      ::close(fd);
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!synced || std::rename(tmp.c_str(), path.c_str()) != 0) {
    *error = "cannot replace '" + path + "': " + std::strerror(errno);
    return false;
  }
  return true;
}

void write_plan_body(std::ostringstream& os, const PublishedPlan& plan) {
  os << "mission " << plan.mission_id << '\n'
     << "current " << (plan.current ? 1 : 0) << '\n'
     << "stamp " << plan.sec << ' ' << plan.nanosec << '\n'
     << "figures " << hex(plan.plan_ms) << ' ' << hex(plan.shooter_length) << ' '
     << hex(plan.hose_route_length) << ' ' << hex(plan.rollback_length) << ' '
     << hex(plan.hose_used) << '\n';
  write_path_block(os, "shooter", plan.shooter);
  write_path_block(os, "hose", plan.hose);
  write_path_block(os, "rollback", plan.rollback);
  write_path_block(os, "laid_hose", plan.laid_hose);
  os << "schedule " << hex(plan.hose_start_delay) << ' ' << plan.schedule.size() << '\n';
  for (const auto& q : plan.schedule)
    os << hex(q.t) << ' ' << hex(q.s_shooter) << ' ' << hex(q.s_hose) << ' ' << hex(q.gap) << '\n';
  os << "time_to_water " << hex(plan.time_to_water) << '\n';
  os << "fire " << (plan.has_fire ? 1 : 0);
  if (plan.has_fire) {
    const coordinator::Fire& f = plan.fire;
    for (double v : {f.center.x, f.center.y, f.radius, f.heat_release_rate, f.wind_direction,
                     f.wind_speed, plan.robot_zone_radius, plan.hose_zone_radius})
      os << ' ' << hex(v);
  }
  os << '\n' << "shooting_pose " << (plan.has_shooting_pose ? 1 : 0);
  if (plan.has_shooting_pose)
    os << ' ' << hex(plan.shooting_pose.x) << ' ' << hex(plan.shooting_pose.y) << ' '
       << hex(plan.shooting_pose.yaw);
  std::string summary = plan.summary;
  std::replace(summary.begin(), summary.end(), '\n', ' ');
  os << '\n' << "summary " << summary.size() << '\n' << summary << '\n';
  os << "candidates " << plan.candidates.size() << '\n';
  for (const PublishedCandidate& c : plan.candidates)
    os << hex(c.pose.x) << ' ' << hex(c.pose.y) << ' ' << hex(c.pose.yaw) << ' '
       << static_cast<int>(c.verdict) << '\n';
  os << "end\n";
}

/// Reads the lines of one plan from "mission" to "end"; false with `why`.
bool read_plan_body(std::istream& f, bool v1, PublishedPlan& p, std::string* why) {
  auto fail = [&](const std::string& w) {
    *why = w;
    return false;
  };
  std::string line;
  if (!std::getline(f, line) || line.rfind("mission ", 0) != 0) return fail("no mission line");
  p.mission_id = line.substr(8);
  if (p.mission_id.empty() || p.mission_id.size() > kMaxMissionIdLength)
    return fail("bad mission id");
  std::string key;
  int current = 0;
  if (!(f >> key >> current) || key != "current") return fail("no current line");
  p.current = current != 0;
  if (!(f >> key >> p.sec >> p.nanosec) || key != "stamp") return fail("no stamp line");
  if (!(f >> key) || key != "figures" || !read_double(f, &p.plan_ms) ||
      !read_double(f, &p.shooter_length) || !read_double(f, &p.hose_route_length) ||
      !read_double(f, &p.rollback_length) || !read_double(f, &p.hose_used))
    return fail("bad figures line");
  constexpr std::size_t kMaxPoints = 10'000'000;
  for (auto [name, out] :
       {std::pair{"shooter", &p.shooter}, std::pair{"hose", &p.hose},
        std::pair{"rollback", &p.rollback}, std::pair{"laid_hose", &p.laid_hose}}) {
    std::string which;
    std::size_t n = 0;
    if (!(f >> key >> which >> n) || key != "path" || which != name || n > kMaxPoints)
      return fail(std::string("bad header of path ") + name);
    // Grown as read: a corrupt count fails at the end of the file, not in the allocation.
    out->reserve(std::min<std::size_t>(n, 4096));
    for (std::size_t i = 0; i < n; ++i) {
      Pose2D q;
      // Positions within 1000 km: beyond, a map cell index would not fit an int.
      if (!read_double(f, &q.x) || !read_double(f, &q.y) || !read_double(f, &q.yaw) ||
          std::abs(q.x) > kMaxCoordinate || std::abs(q.y) > kMaxCoordinate)
        return fail(std::string("bad pose in path ") + name);
      out->push_back(q);
    }
  }
  std::size_t n = 0;
  if (!(f >> key) || key != "schedule" || !read_double(f, &p.hose_start_delay) || !(f >> n) ||
      n > kMaxPoints)
    return fail("bad schedule header");
  p.schedule.reserve(std::min<std::size_t>(n, 4096));
  for (std::size_t i = 0; i < n; ++i) {
    coordinator::ScheduleSample q;
    if (!read_double(f, &q.t) || !read_double(f, &q.s_shooter) || !read_double(f, &q.s_hose) ||
        !read_double(f, &q.gap))
      return fail("bad schedule sample");
    p.schedule.push_back(q);
  }
  if (!v1) {
    if (!(f >> key) || key != "time_to_water" || !read_double(f, &p.time_to_water))
      return fail("bad time_to_water line");
    int flag = -1;
    if (!(f >> key >> flag) || key != "fire" || (flag != 0 && flag != 1))
      return fail("bad fire line");
    p.has_fire = flag == 1;
    if (p.has_fire) {
      coordinator::Fire& fi = p.fire;
      for (double* v :
           {&fi.center.x, &fi.center.y, &fi.radius, &fi.heat_release_rate, &fi.wind_direction,
            &fi.wind_speed, &p.robot_zone_radius, &p.hose_zone_radius})
        if (!read_double(f, v)) return fail("bad fire line");
    }
    if (!(f >> key >> flag) || key != "shooting_pose" || (flag != 0 && flag != 1))
      return fail("bad shooting_pose line");
    p.has_shooting_pose = flag == 1;
    if (p.has_shooting_pose &&
        (!read_double(f, &p.shooting_pose.x) || !read_double(f, &p.shooting_pose.y) ||
         !read_double(f, &p.shooting_pose.yaw)))
      return fail("bad shooting_pose line");
    std::size_t bytes = 0;
    if (!(f >> key >> bytes) || key != "summary" || bytes > 65536 || f.get() != '\n')
      return fail("bad summary line");
    p.summary.assign(bytes, '\0');
    if (!f.read(p.summary.data(), static_cast<std::streamsize>(bytes)) || f.get() != '\n')
      return fail("truncated summary");
    if (!(f >> key >> n) || key != "candidates" || n > kMaxPoints)
      return fail("bad candidates header");
    p.candidates.reserve(std::min<std::size_t>(n, 4096));
    for (std::size_t i = 0; i < n; ++i) {
      PublishedCandidate c;
      int verdict = -1;
      if (!read_double(f, &c.pose.x) || !read_double(f, &c.pose.y) ||
          !read_double(f, &c.pose.yaw) || !(f >> verdict) || verdict < 0 || verdict > kMaxVerdict)
        return fail("bad candidate");
      c.verdict = static_cast<std::uint8_t>(verdict);
      p.candidates.push_back(c);
    }
  }
  if (!(f >> key) || key != "end") return fail("truncated (no end line)");
  return true;
}

}  // namespace

bool save_published_plan(const std::string& path, const PublishedPlan& plan, std::string* error) {
  std::ostringstream os;
  os << kStateMagic << '\n';
  write_plan_body(os, plan);
  return write_atomically(path, os.str(), error);
}

std::optional<PublishedPlan> load_published_plan(const std::string& path, std::string* error) {
  std::ifstream f(path);
  auto fail = [&](const std::string& why) -> std::optional<PublishedPlan> {
    *error = "state file '" + path + "': " + why;
    return std::nullopt;
  };
  if (!f) return fail("cannot be read");
  std::string line;
  if (!std::getline(f, line) || (line != kStateMagic && line != kStateMagicV1))
    return fail("not an ffrs coordinator state");
  PublishedPlan p;
  std::string why;
  if (!read_plan_body(f, line == kStateMagicV1, p, &why)) return fail(why);
  return p;
}

namespace {
constexpr const char* kStateMagicV3 = "ffrs_coordinator_state 3";

void write_text_block(std::ostringstream& os, const char* key, std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  os << key << ' ' << text.size() << '\n' << text << '\n';
}

bool read_text_block(std::istream& f, const char* key, std::string* out) {
  std::string k;
  std::size_t bytes = 0;
  if (!(f >> k >> bytes) || k != key || bytes > 65536 || f.get() != '\n') return false;
  out->assign(bytes, '\0');
  return static_cast<bool>(f.read(out->data(), static_cast<std::streamsize>(bytes))) &&
         f.get() == '\n';
}
}  // namespace

bool save_state(const std::string& path, const std::vector<PublishedPlan>& plans,
                std::string* error) {
  std::ostringstream os;
  os << kStateMagicV3 << '\n' << "plans " << plans.size() << '\n';
  for (const PublishedPlan& p : plans) {
    os << "pair " << p.pair_id << '\n' << "revision " << p.revision << '\n';
    write_text_block(os, "revision_reason", p.revision_reason);
    const coordinator::MissionRequest& r = p.request;
    os << "request " << (p.has_request ? 1 : 0);
    for (double v :
         {r.shooter_pose.x, r.shooter_pose.y, r.shooter_pose.yaw, r.hose_pose.x, r.hose_pose.y,
          r.hose_pose.yaw, r.target.x, r.target.y, r.target.yaw, r.water_source.x, r.water_source.y,
          r.water_source_has_heading ? 1.0 : 0.0, r.water_source_yaw, r.hose_length, r.gap_min,
          r.gap_max, r.shooter_speed, r.hose_speed})
      os << ' ' << hex(v);
    os << '\n';
    write_plan_body(os, p);
  }
  os << "end\n";
  return write_atomically(path, os.str(), error);
}

std::optional<std::vector<PublishedPlan>> load_state(const std::string& path, std::string* error) {
  std::ifstream f(path);
  using Out = std::optional<std::vector<PublishedPlan>>;
  auto fail = [&](const std::string& why) -> Out {
    *error = "state file '" + path + "': " + why;
    return std::nullopt;
  };
  if (!f) return fail("cannot be read");
  std::string line;
  if (!std::getline(f, line)) return fail("not an ffrs coordinator state");
  if (line == kStateMagic || line == kStateMagicV1) {
    PublishedPlan p;
    std::string why;
    if (!read_plan_body(f, line == kStateMagicV1, p, &why)) return fail(why);
    return std::vector<PublishedPlan>{std::move(p)};
  }
  if (line != kStateMagicV3) return fail("not an ffrs coordinator state");
  std::string key;
  std::size_t n = 0;
  if (!(f >> key >> n) || key != "plans" || n > 1024) return fail("bad plans line");
  std::vector<PublishedPlan> out;
  for (std::size_t k = 0; k < n; ++k) {
    PublishedPlan p;
    const std::string at = "plan " + std::to_string(k + 1) + ": ";
    if (!(f >> key) || key != "pair" || f.get() != ' ' || !std::getline(f, p.pair_id) ||
        p.pair_id.empty() || p.pair_id.size() > 64)
      return fail(at + "bad pair line");
    if (!(f >> key >> p.revision) || key != "revision" || p.revision < 1)
      return fail(at + "bad revision line");
    if (!read_text_block(f, "revision_reason", &p.revision_reason))
      return fail(at + "bad revision_reason");
    int has = -1;
    if (!(f >> key >> has) || key != "request" || (has != 0 && has != 1))
      return fail(at + "bad request line");
    p.has_request = has == 1;
    coordinator::MissionRequest& r = p.request;
    double heading = 0;
    for (double* v : {&r.shooter_pose.x, &r.shooter_pose.y, &r.shooter_pose.yaw, &r.hose_pose.x,
                      &r.hose_pose.y, &r.hose_pose.yaw, &r.target.x, &r.target.y, &r.target.yaw,
                      &r.water_source.x, &r.water_source.y, &heading, &r.water_source_yaw,
                      &r.hose_length, &r.gap_min, &r.gap_max, &r.shooter_speed, &r.hose_speed})
      if (!read_double(f, v)) return fail(at + "bad request line");
    r.water_source_has_heading = heading != 0.0;
    std::getline(f, line);  // the rest of the request line
    std::string why;
    if (!read_plan_body(f, false, p, &why)) return fail(at + why);
    r.mission_id = p.mission_id;
    if (p.has_fire) r.fire = p.fire;
    out.push_back(std::move(p));
  }
  if (!(f >> key) || key != "end") return fail("truncated (no end line)");
  return out;
}

namespace {
constexpr const char* kLedgerMagic = "ffrs_coordinator_missions 1";
}  // namespace

bool save_mission_ledger(const std::string& path, const std::vector<MissionRecord>& records,
                         std::string* error) {
  std::ostringstream os;
  os << kLedgerMagic << '\n';
  for (const MissionRecord& r : records) {
    std::string reason = r.reason;
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    os << static_cast<int>(r.state) << ' ' << (r.planned ? 1 : 0) << ' ' << r.id.size() << ' '
       << reason.size() << '\n'
       << r.id << reason << '\n';
  }
  os << "end\n";
  return write_atomically(path, os.str(), error);
}

std::optional<std::vector<MissionRecord>> load_mission_ledger(const std::string& path,
                                                              std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot read mission ledger '" + path + "'";
    return std::nullopt;
  }
  auto bad = [&](const std::string& what) {
    *error = "mission ledger '" + path + "': " + what;
    return std::nullopt;
  };
  std::string line;
  if (!std::getline(in, line) || line != kLedgerMagic) return bad("not a mission ledger");
  std::vector<MissionRecord> out;
  while (std::getline(in, line)) {
    if (line == "end") return out;
    std::istringstream hs(line);
    int state = -1, planned = -1;
    long long id_n = -1, reason_n = -1;
    if (!(hs >> state >> planned >> id_n >> reason_n) || state < 0 || state > 4 ||
        (planned != 0 && planned != 1) || id_n < 1 ||
        id_n > static_cast<long long>(kMaxMissionIdLength) || reason_n < 0 || reason_n > 65536)
      return bad("bad record header after " + std::to_string(out.size()) + " records");
    std::string body(static_cast<std::size_t>(id_n + reason_n + 1), '\0');
    if (!in.read(body.data(), static_cast<std::streamsize>(body.size())) || body.back() != '\n')
      return bad("truncated record after " + std::to_string(out.size()) + " records");
    MissionRecord r;
    r.state = static_cast<coordinator::MissionState>(state);
    r.planned = planned == 1;
    r.id = body.substr(0, static_cast<std::size_t>(id_n));
    r.reason = body.substr(static_cast<std::size_t>(id_n), static_cast<std::size_t>(reason_n));
    out.push_back(std::move(r));
    if (out.size() > 1'000'000) return bad("more than 1,000,000 records");
  }
  return bad("truncated: no 'end'");
}

}  // namespace ffrs::fleet
