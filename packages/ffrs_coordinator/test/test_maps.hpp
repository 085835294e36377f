// The maps the coordinator's tests plan on.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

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

}  // namespace ffrs::coordinator::test
