// Test helper: makes sure Cyclone DDS and Fast DDS only use the loopback configurations, also
// when the test binary is run by hand without the ctest ENVIRONMENT.
#pragma once

#include <cstdlib>
#include <string>

namespace ffrs_test {

inline void require_loopback_env() {
  // overwrite = 0: ctest's ENVIRONMENT (same files) wins when set.
  setenv("CYCLONEDDS_URI", "file://" FFRS_CYCLONE_XML, 0);
  setenv("FASTRTPS_DEFAULT_PROFILES_FILE", FFRS_FASTDDS_XML, 0);
}

}  // namespace ffrs_test
