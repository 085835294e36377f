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
#include "ffrs_io/proc_status.hpp"

namespace ffrs::tools {

using ffrs::io::peak_rss_mib;

}  // namespace ffrs::tools
