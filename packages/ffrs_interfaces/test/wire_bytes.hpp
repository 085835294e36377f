// XCDR1 little-endian bytes of the reference sample of the wire-format tests: a
// geometry_msgs/PoseStamped as a ROS 2 node sends it.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace ffrs_test {

constexpr double kQz = 0.38268343236508984;  // sin(pi/8): yaw 45 deg
constexpr double kQw = 0.9238795325112867;   // cos(pi/8)

/// Builds XCDR1 little-endian bytes: encapsulation header, then primitives aligned to their size
/// relative to the first byte after the header.
class CdrLeBuilder {
 public:
  CdrLeBuilder() : bytes_{0x00, 0x01, 0x00, 0x00} {}  // CDR_LE, options 0

  template <typename T>
  void put(T v) {
    static_assert(std::is_arithmetic<T>::value, "primitives only");
    align(sizeof(T));
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));  // little-endian host (see check_expected_bytes_layout)
    bytes_.insert(bytes_.end(), raw, raw + sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
  }
  const std::vector<unsigned char>& bytes() const { return bytes_; }

 private:
  void align(std::size_t n) {
    while ((bytes_.size() - 4) % n != 0) bytes_.push_back(0);
  }
  std::vector<unsigned char> bytes_;
};

inline std::vector<unsigned char> expected_pose_stamped_bytes() {
  CdrLeBuilder b;
  b.put<std::int32_t>(1);   // header.stamp.sec
  b.put<std::uint32_t>(2);  // header.stamp.nanosec
  b.put_string("map");      // header.frame_id
  for (double v : {1.5, -2.0, 0.0, 0.0, 0.0, kQz, kQw}) b.put<double>(v);
  return b.bytes();
}

inline std::string hex(const std::vector<unsigned char>& v) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) s += (i % 8 == 0) ? '\n' : ' ';
    s += digits[v[i] >> 4];
    s += digits[v[i] & 15];
  }
  return s;
}

inline void check_expected_bytes_layout() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  ASSERT_EQ(first, 1) << "these tests assume a little-endian host";
  const auto bytes = expected_pose_stamped_bytes();
  // 4 header + 4 sec + 4 nanosec + 4 length + 4 "map\0" + 7 doubles at payload offset 16.
  ASSERT_EQ(bytes.size(), 4u + 16u + 7u * 8u);
  EXPECT_EQ(bytes[12], 4);  // string length including the NUL
  EXPECT_EQ(bytes[16], 'm');
  EXPECT_EQ(bytes[19], 0);
}

}  // namespace ffrs_test
