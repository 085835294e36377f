#include "ffrs_io/yaml_fields.hpp"

#include <fstream>
#include <sstream>

namespace ffrs::io::yaml {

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

Setter section(const std::map<std::string, Setter>* fields) {
  return [fields](const YAML::Node& n, const std::string& key, std::string* err) {
    return read_map(n, key, *fields, err);
  };
}

bool parse_text(const std::string& yaml_text, const std::map<std::string, Setter>& fields,
                std::string* err) {
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    if (root.IsNull()) return true;  // empty document: defaults
    return read_map(root, "", fields, err);
  } catch (const YAML::Exception& e) {
    *err = std::string("YAML syntax: ") + e.what();
    return false;
  }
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

}  // namespace ffrs::io::yaml
