#include "ffrs_bridge/schemas.hpp"

#include <cctype>
#include <set>
#include <sstream>

namespace ffrs::bridge {

const std::vector<MsgText>& ros_msg_texts() {
  // The definitions of ROS 2 Humble (rcl_interfaces, common_interfaces), without comments.
  static const std::vector<MsgText> t = {
      {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
      {"builtin_interfaces/Duration", "int32 sec\nuint32 nanosec\n"},
      {"std_msgs/ColorRGBA", "float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n"},
      {"std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
      {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
      {"geometry_msgs/Pose", "Point position\nQuaternion orientation\n"},
      {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Transform", "Vector3 translation\nQuaternion rotation\n"},
      {"geometry_msgs/TransformStamped",
       "std_msgs/Header header\nstring child_frame_id\nTransform transform\n"},
      {"geometry_msgs/PoseStamped", "std_msgs/Header header\nPose pose\n"},
      {"geometry_msgs/PointStamped", "std_msgs/Header header\nPoint point\n"},
      {"geometry_msgs/PoseWithCovariance", "Pose pose\nfloat64[36] covariance\n"},
      {"geometry_msgs/PoseWithCovarianceStamped",
       "std_msgs/Header header\nPoseWithCovariance pose\n"},
      {"nav_msgs/MapMetaData",
       "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 "
       "height\ngeometry_msgs/Pose origin\n"},
      {"nav_msgs/OccupancyGrid", "std_msgs/Header header\nMapMetaData info\nint8[] data\n"},
      {"nav_msgs/Path", "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n"},
      {"sensor_msgs/CompressedImage", "std_msgs/Header header\nstring format\nuint8[] data\n"},
  };
  return t;
}

namespace {

const char* find_text(const std::string& short_name) {
  for (const auto* table : {&ros_msg_texts(), &twin_msg_texts()})
    for (const MsgText& m : *table)
      if (short_name == m.name) return m.text;
  return nullptr;
}

bool is_primitive(const std::string& t) {
  static const std::set<std::string> p = {"bool",   "byte",    "char",    "int8",   "uint8",
                                          "int16",  "uint16",  "int32",   "uint32", "int64",
                                          "uint64", "float32", "float64", "string", "wstring"};
  return p.count(t) > 0;
}

/// The complex field types of a definition, as "pkg/Name", in order of appearance.
std::vector<std::string> complex_types(const std::string& pkg, const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string type;
    if (!(words >> type)) continue;
    const auto bracket = type.find('[');
    if (bracket != std::string::npos) type.resize(bracket);
    const auto bound = type.find("<=");  // string<=N
    if (bound != std::string::npos) type.resize(bound);
    if (type.empty() || is_primitive(type)) continue;
    std::string full = type.find('/') == std::string::npos ? pkg + "/" + type : type;
    full = short_type_name(full);
    if (!full.empty()) out.push_back(full);
  }
  return out;
}

}  // namespace

std::string short_type_name(const std::string& type) {
  const auto first = type.find('/');
  if (first == std::string::npos || first == 0) return {};
  const auto last = type.rfind('/');
  const std::string pkg = type.substr(0, first);
  const std::string name = type.substr(last + 1);
  if (name.empty()) return {};
  if (last != first && type.substr(first, last - first + 1) != "/msg/") return {};
  return pkg + "/" + name;
}

std::optional<std::string> ros2msg_schema(const std::string& type, std::string* err) {
  const std::string root = short_type_name(type);
  const char* root_text = root.empty() ? nullptr : find_text(root);
  if (!root_text) {
    if (err) *err = "no message definition for '" + type + "'";
    return std::nullopt;
  }
  std::string schema = root_text;
  if (!schema.empty() && schema.back() != '\n') schema += '\n';
  std::set<std::string> seen = {root};
  std::vector<std::string> queue = complex_types(root.substr(0, root.find('/')), root_text);
  for (std::size_t i = 0; i < queue.size(); ++i) {
    const std::string dep = queue[i];
    if (!seen.insert(dep).second) continue;
    const char* text = find_text(dep);
    if (!text) {
      if (err) *err = "'" + type + "' uses '" + dep + "', which has no message definition";
      return std::nullopt;
    }
    schema += std::string(80, '=') + "\nMSG: " + dep + "\n" + text;
    if (schema.back() != '\n') schema += '\n';
    for (auto& d : complex_types(dep.substr(0, dep.find('/')), text)) queue.push_back(d);
  }
  return schema;
}

}  // namespace ffrs::bridge
