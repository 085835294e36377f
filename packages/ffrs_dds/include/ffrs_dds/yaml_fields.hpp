/**
 * @file yaml_fields.hpp
 * @brief Strict YAML reading for the components' configurations: every key of a mapping must
 *        be known, every value is checked, and errors name the full key ("planner.search.x").
 */
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <string>

#include "ffrs_dds/dds.hpp"

namespace ffrs::dds::yaml {

/// @brief Stores one value; false with `err` set (naming `key`) when it does not fit.
using Setter = std::function<bool(const YAML::Node&, const std::string& key, std::string* err)>;

/// @brief Reads a mapping whose keys must all be in `fields` ("unknown key 'a.b'" otherwise).
bool read_map(const YAML::Node& node, const std::string& path,
              const std::map<std::string, Setter>& fields, std::string* err);

/// @brief A number of type T ("key 'a.b': expected a number").
template <typename T>
Setter number(T* out) {
  return [out](const YAML::Node& n, const std::string& key, std::string* err) {
    try {
      if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "not a scalar");
      *out = n.as<T>();
      return true;
    } catch (const YAML::Exception&) {
      *err = "key '" + key + "': expected a number";
      return false;
    }
  };
}

Setter boolean(bool* out);
Setter text(std::string* out);
/// @brief A nested mapping read with `fields` (which must outlive the setter).
Setter section(const std::map<std::string, Setter>* fields);
/// @brief {reliability: reliable|best_effort, durability: volatile|transient_local, depth: N}.
Setter qos_block(QosSpec* q);
/// @brief Reads the file at `path` and hands its text to `parse`; errors are prefixed with the
/// path ("cannot read config file ..." when it cannot be read).
bool load_file(const std::string& path,
               const std::function<bool(const std::string& text, std::string* err)>& parse,
               std::string* error);

/// @brief Letters, digits, '_' and '/', not empty, no leading or trailing '/'.
bool valid_topic_name(const std::string& s);

}  // namespace ffrs::dds::yaml
