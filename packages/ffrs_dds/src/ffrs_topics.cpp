// ffrs_topics: prints the ffrs topic table (ffrs_interfaces/topics.hpp) as text or JSON, so that
// scripts and the Python tests take topic names, types and QoS from the same source as the code.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "ffrs_interfaces/topics.hpp"

namespace {

/// The key of a topic for scripts: its name without the "ffrs/" namespace, "/" as "_"
/// ("ffrs/plan_status" -> "plan_status", "shooter/plan" -> "shooter_plan").
std::string key_of(const std::string& name) {
  std::string k = name.rfind("ffrs/", 0) == 0 ? name.substr(5) : name;
  for (char& c : k)
    if (c == '/') c = '_';
  return k;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ffrs_topics: the ffrs topic table (names without rt/ and prefix, types, QoS)"};
  bool json = false;
  app.add_flag("--json", json,
               "one JSON array of {key, name, ros_type, dds_type, reliable, "
               "transient_local, depth}");
  CLI11_PARSE(app, argc, argv);
  namespace t = ffrs::topics;
  if (json) std::printf("[\n");
  bool first = true;
  for (const t::Topic& topic : t::kAll) {
    const t::QosSpec q = t::qos(topic.profile);
    if (json) {
      // Names and types are plain identifiers and slashes: nothing to escape.
      std::printf(
          "%s  {\"key\": \"%s\", \"name\": \"%s\", \"ros_type\": \"%s\", \"dds_type\": "
          "\"%s\", \"reliable\": %s, \"transient_local\": %s, \"depth\": %d}",
          first ? "" : ",\n", key_of(topic.name).c_str(), topic.name, topic.ros_type,
          topic.dds_type, q.reliable ? "true" : "false", q.transient_local ? "true" : "false",
          q.depth);
    } else {
      std::printf("%-22s %-46s %s %s depth %d\n", topic.name, topic.ros_type,
                  q.reliable ? "reliable" : "best_effort",
                  q.transient_local ? "transient_local" : "volatile", q.depth);
    }
    first = false;
  }
  if (json) std::printf("\n]\n");
  return 0;
}
