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
