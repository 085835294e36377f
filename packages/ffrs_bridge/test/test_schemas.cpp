#include <gtest/gtest.h>

#include "ffrs_bridge/schemas.hpp"
#include "ffrs_interfaces/topics.hpp"

using namespace ffrs::bridge;

namespace {
const std::string kSep = std::string(80, '=') + "\n";
}

TEST(Schemas, PathConcatenatesItsDependenciesOnce) {
  const auto s = ros2msg_schema("nav_msgs/msg/Path");
  ASSERT_TRUE(s);
  const std::string expect =
      "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n" + kSep +
      "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring "
      "frame_id\n" +
      kSep + "MSG: geometry_msgs/PoseStamped\nstd_msgs/Header header\nPose pose\n" + kSep +
      "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n" + kSep +
      "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n" + kSep +
      "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n" + kSep +
      "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z "
      "0\nfloat64 w 1\n";
  EXPECT_EQ(*s, expect);
}

TEST(Schemas, EveryTopicOfTheTableHasOne) {
  for (const auto& t : ffrs::topics::kAll) {
    std::string err;
    const auto s = ros2msg_schema(t.ros_type, &err);
    ASSERT_TRUE(s) << t.ros_type << ": " << err;
    EXPECT_FALSE(s->empty());
  }
  // Same-package names resolve in the package of the definition that uses them.
  const auto z = ros2msg_schema("ffrs_msgs/msg/HazardZones");
  ASSERT_TRUE(z);
  EXPECT_NE(z->find("MSG: ffrs_msgs/HazardZone\n"), std::string::npos);
  const auto ms = ros2msg_schema("ffrs_msgs/msg/MissionStatus");
  ASSERT_TRUE(ms);
  EXPECT_NE(ms->find("MSG: ffrs_msgs/ShootingCandidate\n"), std::string::npos);
  EXPECT_NE(ms->find("MSG: ffrs_msgs/Fire\n"), std::string::npos);
}

TEST(Schemas, MarkerArrayAndTfMessage) {
  const auto m = ros2msg_schema("visualization_msgs/msg/MarkerArray");
  ASSERT_TRUE(m);
  EXPECT_LT(m->find("Marker[] markers\n"), m->find(kSep)) << *m;
  for (const char* dep :
       {"visualization_msgs/Marker", "std_msgs/Header", "geometry_msgs/Pose",
        "geometry_msgs/Vector3", "std_msgs/ColorRGBA", "builtin_interfaces/Duration",
        "geometry_msgs/Point", "sensor_msgs/CompressedImage", "visualization_msgs/UVCoordinate",
        "visualization_msgs/MeshFile", "builtin_interfaces/Time"}) {
    const std::string head = kSep + "MSG: " + dep + "\n";
    EXPECT_NE(m->find(head), std::string::npos) << dep;
    EXPECT_EQ(m->find(head), m->rfind(head)) << dep << " appears once";
  }
  EXPECT_NE(m->find("int32 DELETEALL=3\n"), std::string::npos);
  const auto tf = ros2msg_schema("tf2_msgs/msg/TFMessage");
  ASSERT_TRUE(tf);
  EXPECT_LT(tf->find("geometry_msgs/TransformStamped[] transforms\n"), tf->find(kSep)) << *tf;
  for (const char* dep : {"geometry_msgs/TransformStamped", "geometry_msgs/Transform",
                          "geometry_msgs/Vector3", "geometry_msgs/Quaternion"})
    EXPECT_NE(tf->find(kSep + "MSG: " + dep + "\n"), std::string::npos) << dep;
}

TEST(Schemas, UnknownTypes) {
  std::string err;
  EXPECT_FALSE(ros2msg_schema("nav_msgs/msg/Odometry", &err));
  EXPECT_EQ(err, "no message definition for 'nav_msgs/msg/Odometry'");
  EXPECT_FALSE(ros2msg_schema("Path", &err));
  EXPECT_FALSE(ros2msg_schema("nav_msgs/srv/Path", &err));
  EXPECT_EQ(short_type_name("nav_msgs/msg/Path"), "nav_msgs/Path");
  EXPECT_EQ(short_type_name("nav_msgs/Path"), "nav_msgs/Path");
  EXPECT_EQ(short_type_name("/Path"), "");
}
