// Shared helpers of the command-line tools: option parsing helpers, memory and terminal facts.
#pragma once

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ffrs_core/planner.hpp"
#include "ffrs_core/types.hpp"

namespace ffrs::tools {

/// Parses "x,y,yaw_deg" into a pose (yaw given in degrees on the command line).
inline std::optional<Pose2D> parse_pose_deg(const std::string& s, std::string* error) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      *error = "'" + s + "' is not x,y,yaw_deg (bad number '" + item + "')";
      return std::nullopt;
    }
  }
  if (v.size() != 3) {
    *error = "'" + s + "' is not x,y,yaw_deg (need three numbers)";
    return std::nullopt;
  }
  Pose2D p{v[0], v[1], v[2] * kPi / 180.0};
  if (!is_finite(p)) {
    *error = "'" + s + "' has a non-finite value";
    return std::nullopt;
  }
  return p;
}

/// Peak resident set size of this process [MiB] (VmHWM), or -1 when unknown.
inline double peak_rss_mib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream is(line.substr(6));
      double kb = 0;
      is >> kb;
      return kb / 1024.0;
    }
  }
  return -1.0;
}

}  // namespace ffrs::tools
