// Fuzz target: the pose inputs, PoseStamped (goal_pose, the coordinator's robot poses) and
// PoseWithCovarianceStamped (initialpose), through ffrs::dds::pose_from_msg, with arbitrary
// positions and quaternions (NaN, Inf, non-normalised, roll and pitch).
// Invariants (convert.hpp): non-finite values, quaternions with |norm - 1| > 1e-3 and rotations
// not about z are rejected with a reason; an accepted pose is finite with yaw in [-pi, pi], keeps
// x and y, and survives pose_to_msg -> pose_from_msg.
#include <cmath>
#include <string>

#include "ffrs_dds/convert.hpp"
#include "fuzz_common.hpp"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"

namespace {

void check_pose(const geometry_msgs_msg_dds__Pose_& m) {
  std::string err;
  const auto p = ffrs::dds::pose_from_msg(m, &err);
  const auto& q = m.orientation;
  const bool finite = std::isfinite(m.position.x) && std::isfinite(m.position.y) &&
                      std::isfinite(m.position.z) && std::isfinite(q.x) && std::isfinite(q.y) &&
                      std::isfinite(q.z) && std::isfinite(q.w);
  ffrs::fuzz::record(p.has_value());
  if (!p) {
    FFRS_FUZZ_CHECK(!err.empty(), "rejected pose without a reason");
    return;
  }
  FFRS_FUZZ_CHECK(finite, "non-finite pose accepted");
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  FFRS_FUZZ_CHECK(std::abs(n - 1.0) <= 1e-3, "non-normalised quaternion accepted");
  FFRS_FUZZ_CHECK(std::abs(q.x) <= 1e-3 && std::abs(q.y) <= 1e-3, "roll/pitch accepted");
  FFRS_FUZZ_CHECK(ffrs::is_finite(*p) && std::abs(p->yaw) <= ffrs::kPi, "bad planar pose");
  FFRS_FUZZ_CHECK(p->x == m.position.x && p->y == m.position.y, "position changed");
  const auto back = ffrs::dds::pose_from_msg(ffrs::dds::pose_to_msg(*p), &err);
  FFRS_FUZZ_CHECK(back.has_value(), "round trip rejected: " + err);
  FFRS_FUZZ_CHECK(std::abs(ffrs::normalize_angle(back->yaw - p->yaw)) < 1e-9, "round trip yaw");
}

geometry_msgs_msg_dds__Pose_ fuzz_pose(ffrs::fuzz::ByteReader& in) {
  geometry_msgs_msg_dds__Pose_ p{};
  p.position.x = in.interesting_double(-1e3, 1e3);
  p.position.y = in.interesting_double(-1e3, 1e3);
  p.position.z = in.boolean() ? 0.0 : in.interesting_double(-1, 1);
  if (in.boolean()) {
    const double yaw = in.interesting_double(-10, 10);
    const double eps = in.boolean() ? 0.0 : in.fraction(-2e-3, 2e-3);
    p.orientation.x = in.boolean() ? eps : 0.0;
    p.orientation.y = in.boolean() ? eps : 0.0;
    p.orientation.z = std::sin(0.5 * yaw);
    p.orientation.w = std::cos(0.5 * yaw) + (in.boolean() ? eps : 0.0);
  } else {
    p.orientation.x = in.interesting_double(-1, 1);
    p.orientation.y = in.interesting_double(-1, 1);
    p.orientation.z = in.interesting_double(-1, 1);
    p.orientation.w = in.interesting_double(-1, 1);
  }
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ffrs::fuzz::ByteReader in(data, size);
  std::string frame = in.string(12);
  if (in.boolean()) {
    geometry_msgs_msg_dds__PoseStamped_ m{};
    m.header.frame_id = frame.data();
    m.header.stamp.sec = in.raw<int32_t>();
    m.header.stamp.nanosec = in.raw<uint32_t>();
    m.pose = fuzz_pose(in);
    check_pose(m.pose);
  } else {
    geometry_msgs_msg_dds__PoseWithCovarianceStamped_ m{};
    m.header.frame_id = frame.data();
    m.pose.pose = fuzz_pose(in);
    for (double& c : m.pose.covariance) c = in.remaining() ? in.interesting_double(-1, 1) : 0.0;
    check_pose(m.pose.pose);
  }
  return 0;
}
