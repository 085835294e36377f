// The maps the coordinator's tests plan on, and their configuration.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "ffrs_coordinator/mission.hpp"
#include "ffrs_core/collision_checker.hpp"
#include "ffrs_io/map_io.hpp"

namespace ffrs::coordinator::test {

/// The default map (config/maps/petrochem.yaml), loaded once; a test that cannot load it fails.
inline std::shared_ptr<const MapContext> plant_map() {
  static std::shared_ptr<const MapContext> ctx = [] {
    std::string err;
    auto g = ffrs::io::load_map_yaml(FFRS_COORDINATOR_TEST_MAP, &err);
    if (!g) {
      ADD_FAILURE() << "cannot load " << FFRS_COORDINATOR_TEST_MAP << ": " << err;
      std::abort();
    }
    return std::make_shared<const MapContext>(std::move(*g));
  }();
  return ctx;
}

/// The default configuration with every wall-clock budget multiplied by FFRS_TEST_TIME_SCALE
/// (default 1): scripts/test_sanitizers.sh sets it so that the slower sanitizer build does the
/// same work within its budgets as the Release build, and the tests check the same outcomes.
inline MissionPlannerConfig config() {
  MissionPlannerConfig c;
  const char* env = std::getenv("FFRS_TEST_TIME_SCALE");
  const double k = env ? std::atof(env) : 1.0;
  if (!(k > 0)) {
    ADD_FAILURE() << "FFRS_TEST_TIME_SCALE must be > 0, is '" << env << "'";
    return c;
  }
  for (double* b : {&c.route_time_budget, &c.join_time_budget, &c.rollback_time_budget,
                    &c.rollback_improve_min_budget, &c.mission_time_budget, &c.via_time_budget,
                    &c.planner.search.time_budget, &c.fire.candidate_time_budget,
                    &c.fire.time_budget, &c.fire.improve_time_budget})
    *b *= k;
  return c;
}

}  // namespace ffrs::coordinator::test
