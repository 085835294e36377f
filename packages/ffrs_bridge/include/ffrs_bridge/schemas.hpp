/**
 * @file schemas.hpp
 * @brief ROS 2 message definitions (`ros2msg` schemas) of the types that ffrs_bridge
 *        advertises: the .msg twins in idl/<pkg>/ros2/msg/ (ffrs_msgs, visualization_msgs,
 *        tf2_msgs; embedded at build time) and the standard ROS 2 types they use
 *        (builtin_interfaces, std_msgs, geometry_msgs, nav_msgs, sensor_msgs), with the dependent
 * definitions concatenated the way ROS 2 and Foxglove expect them.
 */
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace ffrs::bridge {

/// @brief One message definition: "pkg/Name" and the text of its .msg file.
struct MsgText {
  const char* name;
  const char* text;
};

/// @brief The .msg twins of idl/<pkg>/ros2/msg/ ("pkg/Name": ffrs_msgs, visualization_msgs,
/// tf2_msgs), embedded at build time.
const std::vector<MsgText>& twin_msg_texts();
/// @brief The standard ROS 2 definitions known to the bridge ("pkg/Name").
const std::vector<MsgText>& ros_msg_texts();

/// @brief The full ros2msg schema of a type ("pkg/msg/Name" or "pkg/Name"): its own text, then
/// for every type it uses (transitively, each once, in order of first use) a line of 80 '=',
/// a line "MSG: pkg/Name" and that type's text. Field types without a package name refer to
/// the same package. std::nullopt, with the reason in `err`, when a type is unknown.
std::optional<std::string> ros2msg_schema(const std::string& type, std::string* err = nullptr);

/// @brief "pkg/Name" of "pkg/msg/Name" or "pkg/Name"; empty when `type` is neither.
std::string short_type_name(const std::string& type);

}  // namespace ffrs::bridge
