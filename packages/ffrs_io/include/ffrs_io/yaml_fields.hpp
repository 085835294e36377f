/**
 * @file yaml_fields.hpp
 * @brief Strict YAML reading (yaml-cpp) for configuration files: every key of a mapping must be
 *        known, every value is checked, and errors name the full key ("planner.search.step").
 *        Shared by the vehicle profiles (ffrs_io) and the components' configurations (ffrs_dds).
 */
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <string>

namespace ffrs::io::yaml {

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

/// @brief true or false ("key 'a.b': expected true or false").
Setter boolean(bool* out);
/// @brief Any scalar, as text.
Setter text(std::string* out);
/// @brief A nested mapping read with `fields` (which must outlive the setter).
Setter section(const std::map<std::string, Setter>* fields);

/// @brief Parses YAML text with `fields` at the top level; an empty document changes nothing.
/// Syntax errors are reported as "YAML syntax: ...".
bool parse_text(const std::string& yaml_text, const std::map<std::string, Setter>& fields,
                std::string* err);

/// @brief Reads the file at `path` and hands its text to `parse`; errors are prefixed with the
/// path ("cannot read config file ..." when it cannot be read).
bool load_file(const std::string& path,
               const std::function<bool(const std::string& text, std::string* err)>& parse,
               std::string* error);

}  // namespace ffrs::io::yaml
