#include "ffrs_dds/yaml_fields.hpp"

#include <cctype>

namespace ffrs::dds::yaml {

// A QoS block: {reliability: reliable|best_effort, durability: volatile|transient_local,
// depth: N}.
Setter qos_block(QosSpec* q) {
  return [q](const YAML::Node& n, const std::string& key, std::string* err) {
    std::string rel = q->reliable ? "reliable" : "best_effort";
    std::string dur = q->transient_local ? "transient_local" : "volatile";
    const std::map<std::string, Setter> f{
        {"reliability", text(&rel)}, {"durability", text(&dur)}, {"depth", number(&q->depth)}};
    if (!read_map(n, key, f, err)) return false;
    if (rel != "reliable" && rel != "best_effort") {
      *err = "key '" + key + ".reliability': expected reliable or best_effort";
      return false;
    }
    if (dur != "volatile" && dur != "transient_local") {
      *err = "key '" + key + ".durability': expected volatile or transient_local";
      return false;
    }
    if (q->depth < 1 || q->depth > 100000) {
      *err = "key '" + key + ".depth': must be in [1, 100000]";
      return false;
    }
    q->reliable = rel == "reliable";
    q->transient_local = dur == "transient_local";
    return true;
  };
}

bool valid_topic_name(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/')) return false;
  return s.front() != '/' && s.back() != '/';
}

}  // namespace ffrs::dds::yaml
