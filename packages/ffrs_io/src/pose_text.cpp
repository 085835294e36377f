#include "ffrs_io/pose_text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace ffrs::io {

std::optional<Pose2D> parse_pose_deg(const std::string& text, std::string* error,
                                     bool yaw_optional) {
  auto fail = [&](const std::string& why) -> std::optional<Pose2D> {
    if (error) *error = "'" + text + "' is not x,y,yaw_deg (" + why + ")";
    return std::nullopt;
  };
  std::vector<std::string> parts(1);
  for (char c : text) {
    if (c == ',')
      parts.emplace_back();
    else
      parts.back() += c;
  }
  std::vector<double> v;
  for (const std::string& item : parts) {
    char* end = nullptr;
    errno = 0;
    const double d = item.empty() ? 0.0 : std::strtod(item.c_str(), &end);
    if (item.empty() || errno != 0 || end != item.c_str() + item.size())
      return fail("bad number '" + item + "'");
    if (!std::isfinite(d)) return fail("non-finite value '" + item + "'");
    v.push_back(d);
  }
  if (v.size() == 2 && yaw_optional) v.push_back(0.0);
  if (v.size() != 3) return fail(yaw_optional ? "need two or three numbers" : "need three numbers");
  return Pose2D{v[0], v[1], v[2] * kPi / 180.0};
}

}  // namespace ffrs::io
