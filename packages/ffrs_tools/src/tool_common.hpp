// Shared helpers of the command-line tools: option parsing helpers, memory and terminal facts.
#pragma once

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ffrs_core/collision_checker.hpp"
#include "ffrs_core/planner.hpp"
#include "ffrs_core/types.hpp"
#include "ffrs_io/map_io.hpp"
#include "ffrs_io/problem_io.hpp"
#include "ffrs_io/proc_status.hpp"

namespace ffrs::tools {

using ffrs::io::peak_rss_mib;

/// @brief A benchmark problem with its map loaded.
struct LoadedProblem {
  ffrs::io::Problem problem;
  std::shared_ptr<const MapContext> map;
};

/// @brief Loads a problem file and its map; on failure prints "<tool>: <reason>" to stderr.
inline std::optional<LoadedProblem> load_problem_and_map(const std::string& path,
                                                         const char* tool) {
  std::string err;
  auto problem = ffrs::io::load_problem(path, &err);
  if (!problem) {
    std::cerr << tool << ": " << err << "\n";
    return std::nullopt;
  }
  auto grid = ffrs::io::load_map_yaml(problem->map_yaml, &err);
  if (!grid) {
    std::cerr << tool << ": " << err << "\n";
    return std::nullopt;
  }
  return LoadedProblem{std::move(*problem), std::make_shared<const MapContext>(std::move(*grid))};
}

}  // namespace ffrs::tools
