#include "ffrs_dds/yaml_fields.hpp"

#include <cctype>
#include <fstream>
#include <sstream>

namespace ffrs::dds::yaml {

bool read_map(const YAML::Node& node, const std::string& path,
              const std::map<std::string, Setter>& fields, std::string* err) {
  if (!node.IsMap()) {
    *err = "'" + path + "' must be a mapping";
    return false;
  }
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string full = path.empty() ? key : path + "." + key;
    auto it = fields.find(key);
    if (it == fields.end()) {
      *err = "unknown key '" + full + "'";
      return false;
    }
    if (!it->second(kv.second, full, err)) return false;
  }
  return true;
}

Setter boolean(bool* out) {
  return [out](const YAML::Node& n, const std::string& key, std::string* err) {
    try {
      *out = n.as<bool>();
      return true;
    } catch (const YAML::Exception&) {
      *err = "key '" + key + "': expected true or false";
      return false;
    }
  };
}

Setter text(std::string* out) {
  return [out](const YAML::Node& n, const std::string& key, std::string* err) {
    if (!n.IsScalar()) {
      *err = "key '" + key + "': expected a string";
      return false;
    }
    *out = n.as<std::string>();
    return true;
  };
}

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

Setter section(const std::map<std::string, Setter>* fields) {
  return [fields](const YAML::Node& n, const std::string& key, std::string* err) {
    return read_map(n, key, *fields, err);
  };
}

bool valid_topic_name(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/')) return false;
  return s.front() != '/' && s.back() != '/';
}


bool load_file(const std::string& path,
               const std::function<bool(const std::string& text, std::string* err)>& parse,
               std::string* error) {
  std::ifstream f(path);
  if (!f) {
    *error = "cannot read config file '" + path + "'";
    return false;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  std::string err;
  if (!parse(ss.str(), &err)) {
    *error = path + ": " + err;
    return false;
  }
  return true;
}

}  // namespace ffrs::dds::yaml
