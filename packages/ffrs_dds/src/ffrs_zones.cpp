// ffrs_zones: publishes headquarters' hazard zones (ffrs_msgs/HazardZones) on
// rt/<prefix>ffrs/hazard_zones, transient local, and keeps the writer (and so the set, for
// planners and coordinators that start later) until SIGINT / SIGTERM or --for seconds.
// Every publication replaces the whole set; --clear publishes an empty set. The zones get the
// checks every reader applies (ffrs_dds/zones_msg.hpp) before anything is sent: a bad zone is
// an error (exit 2) naming it, nothing is published.
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "ffrs_dds/cli_security.hpp"
#include "ffrs_dds/convert.hpp"
#include "ffrs_dds/dds.hpp"
#include "ffrs_dds/zones_msg.hpp"
#include "ffrs_msgs/msg/HazardZones.h"

namespace {

constexpr const char* kFileFormat = R"(zones file (--file), YAML:
  zones:                       # the set; an empty list clears it
    - id: gas-cloud-3          # required, unique in the set
      circle: {x: 40.0, y: 22.5, radius: 6.0}       # [m] centre and radius, map frame
    - id: collapsed-hall
      polygon: [[60, 10], [72, 10], [72, 25], [60, 25]]  # [m] >= 3 vertices, simple, not closed
A bare list (without the "zones:" key) is accepted too. Unknown keys are errors.)";

bool parse_number(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (true) {
    const std::size_t b = s.find(sep, a);
    out.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) return out;
    a = b + 1;
  }
}

// "ID:rest" -> id, rest (the last ':' separates: the coordinates contain none).
bool split_id(const std::string& arg, std::string* id, std::string* rest) {
  const std::size_t c = arg.rfind(':');
  if (c == std::string::npos || c == 0) return false;
  *id = arg.substr(0, c);
  *rest = arg.substr(c + 1);
  return true;
}

bool parse_circle(const std::string& arg, ffrs::Zone* z, std::string* err) {
  std::string rest;
  const auto parts = split_id(arg, &z->id, &rest) ? split(rest, ',') : std::vector<std::string>{};
  double v[3];
  if (parts.size() != 3 || !parse_number(parts[0], &v[0]) || !parse_number(parts[1], &v[1]) ||
      !parse_number(parts[2], &v[2])) {
    *err = "--circle '" + arg + "': expected ID:X,Y,R (metres)";
    return false;
  }
  z->kind = ffrs::Zone::Kind::kCircle;
  z->center = {v[0], v[1]};
  z->radius = v[2];
  return true;
}

bool parse_polygon(const std::string& arg, ffrs::Zone* z, std::string* err) {
  std::string rest;
  if (!split_id(arg, &z->id, &rest)) {
    *err = "--polygon '" + arg + "': expected ID:X1,Y1;X2,Y2;X3,Y3... (metres)";
    return false;
  }
  z->kind = ffrs::Zone::Kind::kPolygon;
  for (const std::string& vertex : split(rest, ';')) {
    const auto xy = split(vertex, ',');
    ffrs::Point2 p;
    if (xy.size() != 2 || !parse_number(xy[0], &p.x) || !parse_number(xy[1], &p.y)) {
      *err = "--polygon '" + arg + "': vertex '" + vertex + "' is not X,Y (metres)";
      return false;
    }
    z->polygon.push_back(p);
  }
  return true;
}

double yaml_number(const YAML::Node& n, const std::string& where) {
  if (!n || !n.IsScalar()) throw std::runtime_error(where + ": expected a number");
  double v = 0;
  if (!parse_number(n.Scalar(), &v)) throw std::runtime_error(where + ": expected a number");
  return v;
}

ffrs::Zone yaml_zone(const YAML::Node& item, const std::string& where) {
  if (!item.IsMap()) throw std::runtime_error(where + ": expected a map {id, circle | polygon}");
  ffrs::Zone z;
  bool shape = false;
  for (const auto& kv : item) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    if (key == "id") {
      if (!v.IsScalar()) throw std::runtime_error(where + ".id: expected text");
      z.id = v.Scalar();
    } else if (key == "circle") {
      if (shape) throw std::runtime_error(where + ": give either circle or polygon");
      shape = true;
      if (!v.IsMap()) throw std::runtime_error(where + ".circle: expected {x, y, radius}");
      for (const auto& c : v) {
        const std::string k = c.first.as<std::string>();
        if (k != "x" && k != "y" && k != "radius")
          throw std::runtime_error(where + ".circle: unknown key '" + k + "' (x, y, radius)");
      }
      z.kind = ffrs::Zone::Kind::kCircle;
      z.center = {yaml_number(v["x"], where + ".circle.x"),
                  yaml_number(v["y"], where + ".circle.y")};
      z.radius = yaml_number(v["radius"], where + ".circle.radius");
    } else if (key == "polygon") {
      if (shape) throw std::runtime_error(where + ": give either circle or polygon");
      shape = true;
      if (!v.IsSequence()) throw std::runtime_error(where + ".polygon: expected [[x, y], ...]");
      z.kind = ffrs::Zone::Kind::kPolygon;
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string w = where + ".polygon[" + std::to_string(i) + "]";
        if (!v[i].IsSequence() || v[i].size() != 2)
          throw std::runtime_error(w + ": expected [x, y]");
        z.polygon.push_back({yaml_number(v[i][0], w + "[0]"), yaml_number(v[i][1], w + "[1]")});
      }
    } else {
      throw std::runtime_error(where + ": unknown key '" + key + "' (id, circle, polygon)");
    }
  }
  if (!shape) throw std::runtime_error(where + ": give a circle or a polygon");
  return z;
}

bool load_zones_file(const std::string& path, std::vector<ffrs::Zone>* out, std::string* err) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    YAML::Node list = root;
    if (root.IsMap()) {
      for (const auto& kv : root)
        if (kv.first.as<std::string>() != "zones")
          throw std::runtime_error("unknown key '" + kv.first.as<std::string>() + "' (zones)");
      list = root["zones"];
    }
    if (list.IsNull()) return true;  // "zones:" with nothing: an empty set
    if (!list.IsSequence()) throw std::runtime_error("expected a list of zones");
    for (std::size_t i = 0; i < list.size(); ++i)
      out->push_back(yaml_zone(list[i], "zones[" + std::to_string(i) + "]"));
    return true;
  } catch (const YAML::Exception& e) {
    *err = path + ": YAML: " + e.what();
  } catch (const std::runtime_error& e) {
    *err = path + ": " + e.what();
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "ffrs_zones: publish headquarters' hazard zones on rt/<prefix>ffrs/hazard_zones "
      "(transient local; every set replaces the previous one) and keep them published"};
  app.footer(kFileFormat);
  std::vector<std::string> circles, polygons;
  std::string file, frame = "map", prefix;
  bool clear = false;
  int domain = 0;
  double hold = 0.0, wait = 5.0;
  app.add_option("--circle", circles, "a circle ID:X,Y,R [m] (repeatable)");
  app.add_option("--polygon", polygons,
                 "a polygon \"ID:X1,Y1;X2,Y2;X3,Y3\" [m], >= 3 vertices, simple, not closed "
                 "(repeatable)");
  app.add_option("--file", file, "a YAML file with a list of zones (format below)");
  app.add_flag("--clear", clear, "publish an empty set (no zones)");
  app.add_option("--frame", frame, "frame_id of the zones (the planner's robot.frame_id)");
  ffrs::dds::SecurityConfig security;
  ffrs::dds::add_participant_options(app, &domain, &prefix, &security,
                                     "topic prefix after rt/ (test isolation)");
  app.add_option("--wait", wait,
                 "seconds to wait for a reader before publishing (it is "
                 "published in any case: late readers get it)")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--for", hold, "exit after this many seconds (0: until SIGINT / SIGTERM)")
      ->check(CLI::Range(0.0, 1e6));
  CLI11_PARSE(app, argc, argv);

  auto fail = [](const std::string& why) {
    std::fprintf(stderr, "ffrs_zones: %s\n", why.c_str());
    return 2;
  };
  std::vector<ffrs::Zone> zones;
  std::string err;
  for (const std::string& c : circles) {
    ffrs::Zone z;
    if (!parse_circle(c, &z, &err)) return fail(err);
    zones.push_back(std::move(z));
  }
  for (const std::string& c : polygons) {
    ffrs::Zone z;
    if (!parse_polygon(c, &z, &err)) return fail(err);
    zones.push_back(std::move(z));
  }
  const bool from_file = !file.empty();
  if (from_file && !load_zones_file(file, &zones, &err)) return fail(err);
  if (clear && !zones.empty()) return fail("--clear publishes an empty set: give no zones with it");
  if (!clear && zones.empty() && !from_file)
    return fail("nothing to publish: give --circle, --polygon, --file or --clear");
  std::set<std::string> ids;
  for (const ffrs::Zone& z : zones) {
    if (z.id.empty()) return fail("every zone needs an id");
    if (!ids.insert(z.id).second) return fail("zone id '" + z.id + "' is given twice");
  }
  // The checks of every reader: what would be refused there is refused here.
  ffrs::dds::ZonesStorage storage;
  ffrs_msgs_msg_dds__HazardZones_ msg;
  ffrs::dds::zones_to_msg(zones, frame, &storage, &msg);
  if (!ffrs::dds::zones_from_msg(msg, frame, &err)) return fail(err);

  ffrs::dds::warn_if_no_config("ffrs_zones");
  const std::string topic = ffrs::dds::ros_topic(prefix, ffrs::topics::kHazardZones.name);
  try {
    ffrs::dds::Participant p(static_cast<dds_domainid_t>(domain), security);
    const dds_entity_t w =
        p.writer(&ffrs_msgs_msg_dds__HazardZones__desc, topic, ffrs::topics::kHazardZones.profile);
    const bool matched = ffrs::dds::wait_for_readers(w, 1, wait);
    ffrs::dds::now(&msg.header.stamp.sec, &msg.header.stamp.nanosec);
    ffrs::dds::check(dds_write(w, &msg), "dds_write hazard zones");
    if (matched) {
      std::printf("ffrs_zones: published %zu zones on %s\n", zones.size(), topic.c_str());
    } else {
      std::printf(
          "ffrs_zones: published %zu zones on %s (no reader matched within %.1f s; "
          "readers that start later get them)\n",
          zones.size(), topic.c_str(), wait);
    }
    std::fflush(stdout);
    ffrs::dds::wait_for_stop(p.get(), hold);
    // The set is delivered to the readers matched now before the writer goes.
    dds_wait_for_acks(w, DDS_SECS(2));
    return 0;
  } catch (const ffrs::dds::DdsError& e) {
    std::fprintf(stderr, "ffrs_zones: DDS error: %s\n", e.what());
    return 1;
  }
}
